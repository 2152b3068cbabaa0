"""The commands printed in README.md and docs/ answer as the text says, and install what the text says."""

import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]


def _blocks(path):
    return re.findall(r"```[a-z]*\n(.*?)```", path.read_text(encoding="utf-8"), re.S)


def _sessions():
    """``(doc, command, expected output)`` of every fenced block that opens with ``$ optim ...``."""
    for path in DOCS:
        for block in _blocks(path):
            if block.startswith("$ optim "):
                first, _, expected = block.partition("\n")
                yield pytest.param(path, first[2:], expected, id=f"{path.name}: {first[2:60]}")


def _run(cli, command):
    argv = shlex.split(command)
    quiet_stdout = argv[-2:] == [">", "/dev/null"]
    status, out, err = cli(*argv[1:len(argv) - 2 * quiet_stdout])
    return status, err if quiet_stdout else out + err


@pytest.mark.slow
@pytest.mark.parametrize("doc, command, expected", list(_sessions()))
def test_doc_sessions_print_what_the_doc_prints(cli, tmp_path, monkeypatch, doc, command, expected):
    """docs/finland.md says its outputs are verbatim; every ``$ optim`` block is run where its own files are."""
    for block in _blocks(doc):  # the doc's own catalog, written where the commands read it
        if block.startswith("drone_id,"):
            (tmp_path / "my-drones.csv").write_text(block, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    _, printed = _run(cli, command)
    assert printed.rstrip("\n") == expected.rstrip("\n")


def test_the_docs_have_sessions_to_check():
    assert len(list(_sessions())) >= 10


def test_readme_rank_excerpt_is_the_output(cli):
    """The README's example table (``optim rank --distance 42 --payload 0.15``), its ``...`` rows left out."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    command = re.search(r"for example \(`(optim rank [^`]+)`\)", text).group(1)
    block = text.split(f"(`{command}`):\n\n```\n", 1)[1].split("```", 1)[0]
    status, printed = _run(cli, command)
    lines = printed.splitlines()
    shown = [line for line in block.splitlines() if line.strip() != "..."]
    assert status == 0 and len(shown) >= 10 and [line for line in shown if line not in lines] == []
    assert shown[:8] == lines[:8]  # the header, the assumptions and the first rows, in order


def test_readme_version_is_the_package_version():
    import optim

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"optim --version                                    # optim {optim.__version__}\n" in text


def test_no_doc_installs_the_unrelated_pypi_project():
    """``pip install optim`` fetches an unrelated PyPI project of the same name (also 0.1.0); the docs
    told cluster users to run it on every worker host."""
    for path in DOCS:
        text = path.read_text(encoding="utf-8")
        assert not re.search(r"pip install (-U |--upgrade )?optim\b(?![-\w.]*\.whl)", text), path.name
