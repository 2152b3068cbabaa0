"""One rule for every output path a command takes (optim.io.check_output_file; the help texts say it).

A file an option names (report --output, simulate --gantt) goes into a folder that exists: a missing
one is refused in one line naming the option, and nothing is made. An output folder (sweep --out,
study --out) is made if missing, with its parents.
"""

import shutil

import pytest

from optim.cli import build_parser

SIMULATE = ["simulate", "--drone", "Yuneec Mantis Q", "--cell", "25", "--distance", "100"]


def _file_commands(small_sweep, path):
    return {"--output": ["report", small_sweep, "--output", path], "--gantt": [*SIMULATE, "--gantt", path]}


@pytest.mark.parametrize("option", ["--output", "--gantt"])
def test_a_file_in_a_missing_folder_is_refused_naming_the_option(cli, small_sweep, tmp_path, option):
    """report --output made the typo'd folder tree /tmp/nope/ and wrote into it; simulate --gantt refused it."""
    path = tmp_path / "nope" / "deeper" / "x.png"
    status, out, err = cli(*_file_commands(small_sweep, path)[option])
    command = "report" if option == "--output" else "simulate"
    assert status == 2 and out == ""
    assert err == (f"optim {command}: error: {option} {path}: folder {path.parent} does not exist; create it first "
                   "(no folder is made for you)\n")
    assert list(tmp_path.iterdir()) == []


def test_report_output_under_a_file_is_refused(cli, small_sweep, tmp_path):
    (tmp_path / "afile").write_text("x")
    path = tmp_path / "afile" / "r.html"
    status, _, err = cli("report", small_sweep, "--output", path)
    assert status == 2 and err.count("\n") == 1
    assert err.startswith(f"optim report: error: --output {path}: {path.parent} is a file, not a folder")


def test_an_output_folder_is_made_with_its_parents(cli, tmp_path, root):
    spec = tmp_path / "small.toml"
    shutil.copy(root / "studies" / "specs" / "small.toml", spec)
    out = tmp_path / "new" / "deeper" / "out"
    status, _, err = cli("sweep", spec, "--out", out, "--quiet", "--no-figures", "--no-report")
    assert status == 0, err
    assert (out / "manifest.json").is_file()


def _help(parser, command):
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    return {s: a.help for a in sub._actions for s in a.option_strings}


def test_help_texts_state_the_rule():
    parser = build_parser()
    for command, option in (("report", "--output"), ("simulate", "--gantt")):
        assert "its folder must exist: a missing one is refused, never made" in _help(parser, command)[option]
    for command in ("sweep", "study"):
        assert "made if missing, with its parents" in _help(parser, command)["--out"]
    assert "Output paths:" in parser.epilog
