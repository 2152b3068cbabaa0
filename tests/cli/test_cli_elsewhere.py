"""The README's commands run outside the checkout, as after a ``pip install``: what ships inside the package is found.

``optim sweep studies/specs/small.toml`` names a path of the checkout; elsewhere the spec exists only
inside the package (``optim/studies/specs``), and the error said "no such spec file" and nothing
more. The installed layout itself is run by ``tests/api/test_packaging.py`` (slow).
"""

import re

import pytest


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_a_checkout_spec_path_elsewhere_names_the_bundled_spec(cli, elsewhere, root):
    from pathlib import Path

    status, out, err = cli("sweep", "studies/specs/small.toml", "--out", "o")
    head = "optim sweep: error: studies/specs/small.toml: no such spec file; a spec of that name is bundled: "
    assert status == 2 and out == "" and err.startswith(head) and err.count("\n") == 1, err
    bundled = Path(err[len(head):].strip())
    assert bundled.is_absolute() and bundled.read_bytes() == (root / "studies" / "specs" / "small.toml").read_bytes()
    assert list(elsewhere.iterdir()) == []  # nothing written


def test_a_missing_spec_of_no_bundled_name_is_only_missing(cli, elsewhere):
    status, _, err = cli("sweep", "studies/specs/mine.toml", "--out", "o")
    assert status == 2 and err == "optim sweep: error: studies/specs/mine.toml: no such spec file\n"


def test_the_api_names_the_bundled_spec_too(elsewhere):
    import optim

    with pytest.raises(optim.InputError, match=r"^studies/specs/small\.toml: no such spec file; a spec of that "
                                               r"name is bundled: .*small\.toml$"):
        optim.run_sweep("studies/specs/small.toml", "o")
    assert list(elsewhere.iterdir()) == []


def test_a_checkout_study_path_elsewhere_names_the_bundled_study(cli, elsewhere):
    status, _, err = cli("study", "studies/selection_paper.py", "--small")
    assert status == 2 and err == ("optim study: error: studies/selection_paper.py: no such study script; a study "
                                   "of that name is bundled: selection-paper\n")
    assert list(elsewhere.iterdir()) == []


def test_study_help_lists_every_bundled_study(cli, root):
    status, out, _ = cli("study", "--help")
    names = sorted(p.stem.replace("_", "-") for p in (root / "studies").glob("*.py")
                   if "def main(" in p.read_text(encoding="utf-8"))
    text = " ".join(re.sub(r"-\n\s*", "-", out).split())  # argparse wraps the list, also at a hyphen
    assert status == 0 and len(names) >= 6
    assert f"a bundled study ({', '.join(names)})" in text
