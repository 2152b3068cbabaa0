"""The layers point one way: model -> design/search -> sweep -> report/query -> API -> CLI.

Every ``import`` in ``optim/`` (module level and inside functions, read with :mod:`ast`, so a
lazy import counts too) is checked against the layer of the module that makes it. Support
modules (catalogs, weather files, readers, errors, progress reporting, the API's defaults and
keyword checks) share the model's rank: the physics reads them and they may use it, and neither
names a layer above.

The command line calls only the API: ``optim/cli`` imports the public names of ``optim``,
``optim.api*``, ``optim.cli`` and ``optim.errors``, and from anywhere else only the constants,
exception types and progress printers named in :data:`CLI_NAMED`. Whatever else it needs for real
work is then a function of the API, which a script can call too.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "optim"
SUPPORT = {"catalog", "rotorcraft_catalog", "weather", "solar_io", "io", "errors", "fast_agg", "plots", "progress",
           "api_defaults", "api_keywords"}
# the rank of each layer
LAYERS = {"model": 0, "support": 0, "design": 1, "sweep": 2, "report": 2.5, "query": 2.5, "api": 3, "cli": 4}


def _layer(module):
    """The layer of a dotted module name inside optim, or None (the package itself) [-]."""
    parts = module.split(".")
    if parts[0] != "optim" or len(parts) < 2 or parts[1] == "__main__":
        return None
    top = parts[1]
    if top in SUPPORT:
        return "support"
    if top.startswith("api"):
        return "api"
    return top if top in LAYERS else None


def _imports(path):
    """(line, dotted name) of every optim import of a file; ``from optim import x`` names optim.x [-]."""
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            yield from ((node.lineno, a.name) for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "optim":
                yield from ((node.lineno, f"optim.{a.name}") for a in node.names)
            else:
                yield node.lineno, node.module


#: What the command line may import from below the API, by name: constants, exception types, progress printers.
CLI_NAMED = {
    "optim.progress": {"Lines"},                 # the progress line printer of the design search
    "optim.sweep.progress": {"Lines", "describe"},  # the sweep's progress printer and its line
    "optim.sweep": {"OutDirError"},              # an output folder that cannot take the sweep
    "optim.sweep.stop": {"Interrupted"},         # Ctrl-C / SIGTERM stopped the sweep
    "optim.design.robust": {"TYPICAL_NOTE"},     # a note the design table's title repeats
}


def _named_imports(path):
    """(line, module, names) of every optim import of a file; ``import optim.x`` has names None [-]."""
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            yield from ((node.lineno, a.name, None) for a in node.names if a.name.split(".")[0] == "optim")
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0 and \
                node.module.split(".")[0] == "optim":
            yield node.lineno, node.module, [a.name for a in node.names]


def _cli_may_import(module, name):
    """True where the command line may import ``name`` of ``module`` (None: the module itself) [-]."""
    import optim

    if module == "optim":
        return name is None or name in optim.__all__
    top = module.split(".")[1]
    if top.startswith("api") or top in ("cli", "errors"):
        return True
    return name is not None and name in CLI_NAMED.get(module, ())


def _cli_violations():
    found = []
    for path in sorted((PACKAGE / "cli").rglob("*.py")):
        for line, module, names in sorted(_named_imports(path), key=lambda t: t[0]):
            for name in names or [None]:
                if not _cli_may_import(module, name):
                    what = module if name is None else f"{module}.{name}"
                    found.append(f"{path.relative_to(PACKAGE.parent)}:{line}: the CLI imports {what}, below the API")
    return found


def _violations():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = ".".join(("optim",) + path.relative_to(PACKAGE).with_suffix("").parts).removesuffix(".__init__")
        own = _layer(module)
        if own is None:
            continue
        for line, name in _imports(path):
            other = _layer(name)
            if other is not None and LAYERS[other] > LAYERS[own]:
                found.append(f"{path.relative_to(PACKAGE.parent)}:{line}: {own} imports {name} ({other})")
    return found


def test_no_layer_imports_one_above_it():
    assert _violations() == []


@pytest.mark.parametrize("module, layer", [("optim.model.chain", "model"), ("optim.design.robust", "design"),
                                           ("optim.sweep.spec_sun", "sweep"), ("optim.api_run", "api"),
                                           ("optim.api_keywords", "support"), ("optim.cli.design", "cli"),
                                           ("optim.report.manifest", "report"), ("optim", None)])
def test_modules_are_placed_in_their_layer(module, layer):
    assert _layer(module) == layer


def test_the_check_sees_an_upward_import(tmp_path, monkeypatch):
    """A model module importing the API, at module level or inside a function, is reported."""
    fake = tmp_path / "optim"
    (fake / "model").mkdir(parents=True)
    (fake / "model" / "bad.py").write_text("def f():\n    from optim.api_run import run_design\n")
    (fake / "model" / "worse.py").write_text("from optim import cli\n")
    monkeypatch.setitem(globals(), "PACKAGE", fake)
    assert _violations() == ["optim/model/bad.py:2: model imports optim.api_run (api)",
                             "optim/model/worse.py:1: model imports optim.cli (cli)"]


def test_the_cli_imports_only_the_api():
    assert _cli_violations() == []


def test_the_cli_check_sees_an_import_below_the_api(tmp_path, monkeypatch):
    """Module level or inside a function, ``from optim import`` a module, a function of a named module beside
    its allowed type, a whole module: each is reported; the API, errors and the named types are not."""
    fake = tmp_path / "optim"
    (fake / "cli").mkdir(parents=True)
    (fake / "cli" / "bad.py").write_text(
        "from optim import catalog, run_sweep\n"
        "from optim.sweep import OutDirError, run_sweep\n"
        "import optim.report\n"
        "def f():\n"
        "    import optim\n"
        "    from optim.errors import InputError\n"
        "    from optim.api_defaults import DEFAULTS\n"
        "    from optim.sweep.stop import Interrupted\n"
        "    from optim.query import run_query\n")
    monkeypatch.setitem(globals(), "PACKAGE", fake)
    assert _cli_violations() == [
        "optim/cli/bad.py:1: the CLI imports optim.catalog, below the API",
        "optim/cli/bad.py:2: the CLI imports optim.sweep.run_sweep, below the API",
        "optim/cli/bad.py:3: the CLI imports optim.report, below the API",
        "optim/cli/bad.py:9: the CLI imports optim.query.run_query, below the API",
    ]
