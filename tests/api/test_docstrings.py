"""The docstring conventions every module of the package follows (the project's standards).

- References are a numbered list per module, ``.. [1]``, ``.. [2]``, ... in order, and each
  entry gives a DOI (``:doi:```), or says where there is none: an ISBN (a book), a URL (a web
  page), "no DOI" (a standard, a datasheet), "not recorded" (a paper whose DOI the seed text does
  not give), or "full entry in :mod:`optim.X`", a module whose own list holds that work in full.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "optim"
ENTRY = re.compile(r"^\.\. \[(\d+)\] (.*(?:\n   .*)*)", re.M)
POINTER = re.compile(r"full entry in\s+:mod:`([\w.]+)`")
NO_DOI = ("ISBN", "http://", "https://", "no DOI", "not recorded")


def _modules():
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _references(path):
    """(number, entry text on one line) of every reference of a module file [-]."""
    return [(int(m.group(1)), " ".join(m.group(2).split())) for m in ENTRY.finditer(path.read_text())]


def _module_file(name):
    spec = importlib.util.find_spec(name)
    return Path(spec.origin) if spec and spec.origin else None


def problems(path):
    """What is wrong with the references of one module file [-]: a list of one-line messages."""
    out, refs = [], _references(path)
    numbers = [n for n, _ in refs]
    if numbers != list(range(1, len(refs) + 1)):
        out.append(f"numbered {numbers}, not 1..{len(refs)}")
    for n, text in refs:
        pointer = POINTER.search(text)
        if ":doi:`" in text or any(mark in text for mark in NO_DOI):
            continue
        if pointer is None:
            out.append(f"[{n}] has no DOI and does not say why: {text[:80]}")
            continue
        target = _module_file(pointer.group(1))
        surname = text.split(",")[0].split()[-1]
        full = [t for _, t in _references(target)] if target else []
        if not any(surname in t and (":doi:`" in t or any(mark in t for mark in NO_DOI)) for t in full):
            out.append(f"[{n}] points to {pointer.group(1)}, which has no full entry by {surname}")
    return out


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE.parent)))
def test_references_are_numbered_and_cite_a_doi(path):
    assert problems(path) == []


def test_the_check_catches_a_missing_doi_a_gap_and_a_dangling_pointer(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text('"""X.\n\nReferences\n----------\n.. [1] A. Author, J. Sci. 1 (2000) 1.\n'
                   '.. [3] B. Author, the paper (full entry in :mod:`optim.model.chain`).\n"""\n')
    found = problems(bad)
    assert any("numbered [1, 3]" in p for p in found)
    assert any("[1] has no DOI" in p for p in found)
    assert any("no full entry by Author" in p for p in found)
    good = tmp_path / "good.py"
    good.write_text('"""X.\n\nReferences\n----------\n.. [1] W. Woźniak, the paper (full entry in\n'
                    '   :mod:`optim.model.chain`).\n.. [2] A. Book, ISBN 0-00-000000-0.\n"""\n')
    assert problems(good) == []
