"""Every documented parameter, return value and attribute of the package ends in its unit (the project's
standards).

numpydoc ``Parameters``, ``Returns`` and ``Attributes`` entries end in a bracketed unit, optionally
followed by a full stop: ``Chain length D [m].``, ``[-]`` for a dimensionless or non-physical thing
(a table, a flag, a name, an option), ``[m/s], [s]`` for a tuple. A citation such as ``[1]`` is not
a unit.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "optim"
SECTIONS = ("Parameters", "Returns", "Attributes")
UNIT = re.compile(r"\[(?!\d+\])[^\[\]]+\]\.?$")
HEADER = re.compile(r"^(\S.*)\n(-+)$", re.M)
DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


def _modules():
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _sections(doc):
    """(name, body) of every numpydoc section of a cleaned docstring [-]."""
    heads = [m for m in HEADER.finditer(doc) if len(m.group(2)) == len(m.group(1).rstrip())]
    for i, m in enumerate(heads):
        yield m.group(1).rstrip(), doc[m.end():heads[i + 1].start() if i + 1 < len(heads) else len(doc)]


def _entries(body):
    """(first line, description on one line) of every entry of a section: an entry starts at a line
    that does not start with whitespace [-]."""
    out = []
    for line in body.strip("\n").splitlines():
        if line and not line[0].isspace():
            out.append((line.strip(), []))
        elif out and line.strip():
            out[-1][1].append(line.strip())
    return [(head, " ".join(text)) for head, text in out]


def _documented(node, name="<module>"):
    """(qualified name, node) of the module and every class and function in it, however nested [-]."""
    yield name, node
    stack = list(ast.iter_child_nodes(node))
    while stack:
        child = stack.pop(0)
        if isinstance(child, DOCUMENTED[1:]):
            yield from _documented(child, child.name if name == "<module>" else f"{name}.{child.name}")
        else:
            stack[:0] = ast.iter_child_nodes(child)


def problems(path):
    """Every Parameters, Returns or Attributes entry of one module file that does not end in a unit [-]: a
    list of one-line messages naming the file, the function and the entry."""
    rel = path.relative_to(PACKAGE.parent) if path.is_relative_to(PACKAGE.parent) else path.name
    out = []
    for name, node in _documented(ast.parse(path.read_text(), str(path))):
        doc = ast.get_docstring(node)
        for section, body in _sections(doc or ""):
            if section not in SECTIONS:
                continue
            for head, text in _entries(body):
                if not UNIT.search(text):
                    out.append(f"{rel}: {name}: {section} entry '{head}' does not end in a [unit]: "
                               f"...{text[-60:]!r}")
    return out


BAD = '''
class Chain:
    """A chain.

    Attributes
    ----------
    site : tuple
        (latitude [deg], longitude [deg], altitude [m]) for ``clear-sky``.
    """

    def hop(self, distance, drones, rule):
        """Hop.

        Parameters
        ----------
        distance : float
            Chain length D [m]; 10 km by default.
        drones : pandas.DataFrame
            Drone catalog (SI).
        rule : str
            The rule of [1].

        Returns
        -------
        float
            Hop count.
        """
'''
GOOD = '''"""Mod.

Parameters
----------
x
    An entry of a module docstring [-].
"""


class Chain:
    """A chain.

    Attributes
    ----------
    site : tuple
        (latitude, longitude, altitude) for ``clear-sky`` [deg], [deg], [m].
    """


def hop(distance, speed, flight_time):
    """Hop.

    Parameters
    ----------
    distance : float
        Chain length D, 10 km by default
        [m].
    speed, flight_time : float
        Flight speed v [m/s] and flight time t_f [s]

    Returns
    -------
    tuple
        ``(n, s)`` [-], [m].

    Notes
    -----
    Free text, no units needed.
    """
'''


def test_every_parameter_return_value_and_attribute_ends_in_its_unit():
    found = [message for path in _modules() for message in problems(path)]
    assert not found, "\n".join(found)


def test_the_check_catches_an_entry_without_a_unit_and_accepts_one_with_it(tmp_path):
    (tmp_path / "bad.py").write_text(BAD)
    (tmp_path / "good.py").write_text(GOOD)
    found = problems(tmp_path / "bad.py")
    assert len(found) == 5, found
    assert found[0].startswith("bad.py: Chain: Attributes entry 'site : tuple'")
    assert found[1].startswith("bad.py: Chain.hop: Parameters entry 'distance : float'")
    assert any("'drones : pandas.DataFrame'" in p for p in found)
    assert any("'rule : str'" in p for p in found)
    assert any("Returns entry 'float'" in p for p in found)
    assert problems(tmp_path / "good.py") == []
