"""Hardening (issue 7, part 5): specs and catalogs are data only; outputs stay inside --out.

Python code, ``__import__`` calls, pickle bytes and path tricks in user files are either kept
as plain text or refused with one clear line. ``eval``/``exec``/``pickle`` are watched while the
files are loaded and a sweep runs: none of them may be called. Every file a sweep writes lies
inside its ``--out`` folder, whatever the spec or an earlier manifest says.
"""

import builtins
import json
import pickle
import sys
from pathlib import Path

import pandas as pd
import pytest

from optim import catalog, sweep
from optim import rotorcraft_catalog as propulsion
from optim.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "studies" / "specs" / "small.toml"
HEAD = "# catalog: drones\n# version: 1\n"
COLS = "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,price_usd,source\n"
CODE = "__import__('os').system('touch PWNED')"


@pytest.fixture
def no_code_execution(monkeypatch, tmp_path):
    """Fail on any call of eval, exec, compile or pickle loading while the test body runs."""
    calls = []

    def trap(name, original):
        def called(*args, **kwargs):
            caller = sys._getframe(1).f_globals.get("__name__", "")
            text = " ".join(a if isinstance(a, str) else a.decode("latin-1") if isinstance(a, bytes) else ""
                            for a in args)
            # the toolkit itself never evaluates; libraries may exec their own generated code at
            # import time (dataclasses, namedtuple), but never text that came from a user file
            if caller.startswith("optim") or "__import__" in text or "PWNED" in text or name.startswith("pickle"):
                calls.append((name, caller))
                raise AssertionError(f"{name} called from {caller} while handling user data")
            return original(*args, **kwargs)
        return called

    for name in ("eval", "exec"):
        monkeypatch.setattr(builtins, name, trap(name, getattr(builtins, name)))
    for name in ("load", "loads"):
        monkeypatch.setattr(pickle, name, trap(f"pickle.{name}", getattr(pickle, name)))
    monkeypatch.chdir(tmp_path)
    yield calls
    assert calls == []
    assert not (tmp_path / "PWNED").exists()


def test_code_in_a_text_column_is_kept_as_text(tmp_path, no_code_execution):
    path = tmp_path / "d.csv"
    path.write_text(HEAD + COLS + f'1,"{CODE}",3000,11.1,20,50,1.0,300,"{{{{7*7}}}} $(id) `id`"\n', encoding="utf-8")
    frame = catalog.load_drones(path)
    assert frame["model"].iloc[0] == CODE
    assert frame["source"].iloc[0] == "{{7*7}} $(id) `id`"


@pytest.mark.parametrize("value", [CODE, "eval('1+1')", "1+1", "2**10", "lambda: 0", "os.getcwd()"])
def test_code_in_a_number_column_is_refused(value, tmp_path, no_code_execution):
    path = tmp_path / "d.csv"
    path.write_text(HEAD + COLS + f'1,A,"{value}",11.1,20,50,1.0,300,x\n', encoding="utf-8")
    with pytest.raises(InputError, match=r"d\.csv:4: column battery_capacity_mAh: .* is not a number; allowed"):
        catalog.load_drones(path)


def test_pickle_bytes_are_refused_everywhere(tmp_path, no_code_execution):
    blob = pickle.dumps({"distance_km": [50], "exploit": object.__reduce__}, protocol=4)
    for loader, name in ((catalog.load_drones, "d.csv"), (catalog.load_cells, "c.csv"),
                         (propulsion.load_rotorcraft, "r.toml"), (sweep.load_spec, "s.toml")):
        path = tmp_path / name
        path.write_bytes(blob)
        with pytest.raises(InputError) as exc:
            loader(path)
        assert str(path) in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("line,needle", [
    (f'objective = "{CODE}"', "[model] objective: got"),
    ('objective = "__import__"', "[model] objective: got '__import__'; allowed"),
    ("max_hops = \"__import__('sys').exit(3)\"", "[model] max_hops: got"),
])
def test_code_in_spec_values_is_refused(line, needle, tmp_path, no_code_execution):
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL.read_text().replace('objective = "tjt"', line), encoding="utf-8")
    with pytest.raises(InputError) as exc:
        sweep.load_spec(spec)
    assert needle in str(exc.value)


def test_code_as_a_catalog_path_is_only_a_file_name(tmp_path, no_code_execution):
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL.read_text().replace("[catalogs]", f'[catalogs]\ndrones = "{CODE}"'), encoding="utf-8")
    with pytest.raises(InputError, match=r"\[catalogs\] drones: catalog file .* not found"):
        sweep.load_spec(spec)


def test_spec_cannot_name_an_output_path(tmp_path):
    for table, key in (("run", "out"), ("run", "output"), ("model", "figure"), ("catalogs", "out_dir")):
        spec = tmp_path / "s.toml"
        text = SMALL.read_text().replace(f"[{table}]", f'[{table}]\n{key} = "../../escape"')
        spec.write_text(text, encoding="utf-8")
        with pytest.raises(InputError, match=rf"\[{table}\] {key}: unknown key"):
            sweep.load_spec(spec)


def test_a_whole_sweep_runs_no_code(tmp_path, cli, no_code_execution):
    status, _, err = cli("sweep", SMALL, "--out", tmp_path / "o", "--quiet")
    assert status == 0, err


# ---------------------------------------------------------------------------------------
# output paths stay inside --out
# ---------------------------------------------------------------------------------------
def _files(root):
    return {p.resolve() for p in Path(root).rglob("*") if p.is_file()}


def test_every_sweep_output_is_inside_out(tmp_path, cli):
    (tmp_path / "work").mkdir()
    outside_before = _files(tmp_path)
    out = tmp_path / "work" / ".." / "chosen"  # '..' in the option itself is the user's choice
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet")
    assert status == 0, err
    chosen = (tmp_path / "chosen").resolve()
    new = _files(tmp_path) - outside_before
    assert new and all(chosen in p.parents for p in new), sorted(map(str, new))
    manifest = json.loads((chosen / "manifest.json").read_text())
    named = list(manifest["files"]) + [c["file"] for c in manifest["chunks"]] + [c["front_file"] for c in manifest["chunks"]]
    for name in named:
        assert not Path(name).is_absolute() and ".." not in Path(name).parts
        assert (chosen / name).resolve().is_file()


def test_tampered_manifest_cannot_send_reads_or_writes_outside(tmp_path, cli):
    out = tmp_path / "o"
    assert cli("sweep", SMALL, "--out", out, "--quiet")[0] == 0
    victim = tmp_path / "victim.parquet"
    victim.write_bytes(b"precious")
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["status"] = "running"
    manifest["files"] = [str(victim), "../victim.parquet"]
    for chunk in manifest["chunks"]:
        chunk["file"] = "../victim.parquet"
        chunk["front_file"] = str(victim)
    (out / "manifest.json").write_text(json.dumps(manifest))
    (out / "pareto.csv").unlink()
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet", "--resume")
    assert status == 0, err
    assert victim.read_bytes() == b"precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o", "victim.parquet"]
    manifest = json.loads((out / "manifest.json").read_text())
    assert all(c["file"].startswith("chunks/") for c in manifest["chunks"])


def test_out_holding_a_symlink_to_elsewhere_is_refused(tmp_path, cli):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = tmp_path / "o"
    out.mkdir()
    (out / "chunks").symlink_to(elsewhere, target_is_directory=True)
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet")
    assert status == 2 and "not empty and holds no sweep" in err and len(err.splitlines()) == 1
    assert list(elsewhere.iterdir()) == []


def test_catalog_text_reaches_outputs_as_plain_data(tmp_path, cli):
    """A model name that looks like code or a spreadsheet formula is printed back verbatim, never run."""
    path = tmp_path / "d.csv"
    path.write_text(HEAD + COLS + f'1,"{CODE}",3000,11.1,20,50,1.0,300,"=cmd|\' /C calc\'!A0"\n', encoding="utf-8")
    status, out, err = cli("rank", "--drones", path, "--distance", "10", "--format", "json")
    assert status == 0, err
    assert CODE in json.loads(out).__repr__()
    assert not (tmp_path / "PWNED").exists() and not Path("PWNED").exists()
    frame = catalog.load_drones(path)
    assert isinstance(frame, pd.DataFrame) and frame["source"].iloc[0].startswith("=cmd")
