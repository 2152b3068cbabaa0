"""Start-up cost of the command line: ``optim --help`` and every ``optim COMMAND --help`` import no heavy library."""

import json
import subprocess
import sys

#: Libraries that take 0.1-1 s to import; ``--help`` of any command must load none of them.
HEAVY = ("numpy", "pandas", "pyarrow", "scipy", "casadi", "cvxpy", "dask", "distributed", "matplotlib", "pvlib",
         "numba", "duckdb")

#: Run in a fresh interpreter: every command and sub-command the parser has (found by walking it, so a
#: new command is covered without editing this test), each with --help through optim.cli.main, the
#: entry point of the console script. Prints {command: [heavy modules loaded so far]} and each help's length.
_PROBE = """
import argparse, contextlib, io, json, sys
from optim import cli

def commands(parser, prefix=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield prefix + (name,)
                yield from commands(sub, prefix + (name,))

heavy = set(json.loads(sys.argv[1]))
seen = {}
for argv in [()] + list(commands(cli.build_parser())):
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        try:
            status = cli.main([*argv, "--help"])
        except SystemExit as exc:
            status = exc.code
    seen[" ".join(argv)] = {"status": status, "chars": len(text.getvalue()),
                            "heavy": sorted(heavy & {m.split(".")[0] for m in sys.modules})}
print(json.dumps(seen))
"""


def _probe():
    done = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(HEAVY)], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout)


def test_help_of_every_command_imports_nothing_heavy():
    seen = _probe()
    # the walk found the top level, every command of optim --help and the verbs of optim catalog
    assert {"", "rank", "design", "sweep", "study", "catalog", "catalog show", "catalog validate"} <= set(seen)
    for command, facts in seen.items():
        assert facts["status"] == 0 and facts["chars"] > 200, (command, facts)  # the help was printed
        assert facts["heavy"] == [], f"optim {command} --help imported {facts['heavy']}"


def test_help_lists_commands():
    out = subprocess.run([sys.executable, "-m", "optim", "--help"], capture_output=True, text=True, check=True).stdout
    for command in ("rank", "select", "study"):
        assert command in out


def test_version_imports_nothing_heavy():
    code = ("import sys, contextlib, io, optim.cli\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    try: optim.cli.main(['--version'])\n"
            "    except SystemExit: pass\n"
            f"print(out.getvalue().strip()); print(sorted(set({HEAVY!r}) & {{m.split('.')[0] for m in sys.modules}}))")
    version, heavy = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                    check=True).stdout.splitlines()
    import optim

    assert version == f"optim {optim.__version__}" and heavy == "[]"
