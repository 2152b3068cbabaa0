"""Hardening (issue 7, part 3): fuzz the catalog and spec loaders.

Hypothesis feeds random and mutated CSV/TOML text (and raw bytes) to ``load_drones``,
``load_cells``, ``load_rotorcraft`` and ``load_spec``. The only exception allowed to escape is
the toolkit's own :class:`optim.errors.InputError`, and its message must be one line that
names the file. Bounded: a fixed number of examples each, the whole file in ~30 s.
"""

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from optim import catalog, sweep
from optim import rotorcraft_catalog as propulsion
from optim.errors import InputError

SETTINGS = dict(deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

DRONES_TEXT = catalog.catalog_dir().joinpath("drones.csv").read_text(encoding="utf-8")
CELLS_TEXT = catalog.catalog_dir().joinpath("cells.csv").read_text(encoding="utf-8")
ROTOR_TEXT = catalog.catalog_dir().joinpath("rotorcraft.toml").read_text(encoding="utf-8")
SPEC_TEXT = ('[grid]\ndistance_km = [50, 100]\npayload_kg = [0]\nmax_tjt_h = [300]\n\n[model]\nobjective = "tjt"\n'
             'resize = [0.5, 2.0]\nmax_hops = 40\n\n[catalogs]\ndrone_ids = [3, 6]\ncell_ids = [25]\n\n'
             '[run]\nchunk_size = 2\n')

cell_values = st.one_of(
    st.sampled_from(["", "-", "nan", "NaN", "inf", "-inf", "1e309", "-1", "0", "1e300", "abc", "1,5", '"', "#",
                     "\ufeff", "\x00", "1_000", "0x10", " 7 ", "１２", "٣"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**30, 10**30).map(str),
    st.text(max_size=12),
)


def _check_message(exc, path):
    message = str(exc)
    assert "\n" not in message, message
    assert str(path) in message, message


def _load(loader, path):
    try:
        loader(path)
    except InputError as exc:
        _check_message(exc, path)


@st.composite
def mutated(draw, text):
    """A valid file with a few random edits: a cell replaced, a line dropped, duplicated or cut."""
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["cell", "cell", "cell", "drop", "dup", "cut", "insert", "delim"]))
        if op == "cell":
            fields = lines[i].split(",")
            j = draw(st.integers(0, len(fields) - 1))
            fields[j] = draw(cell_values)
            lines[i] = ",".join(fields)
        elif op == "drop" and len(lines) > 1:
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "cut":
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
        elif op == "insert":
            lines.insert(i, draw(st.text(max_size=30)))
        elif op == "delim":
            lines[i] = lines[i].replace(",", draw(st.sampled_from([";", "\t", "|", ",,"])))
    return "\n".join(lines) + draw(st.sampled_from(["", "\n", "\r\n"]))


def _bytes_of(text):
    return text.encode("utf-8", "surrogatepass")


@settings(max_examples=200, **SETTINGS)
@given(text=mutated(DRONES_TEXT))
def test_fuzz_drone_catalog(text, tmp_path):
    path = tmp_path / "d.csv"
    path.write_bytes(_bytes_of(text))
    _load(catalog.load_drones, path)


@settings(max_examples=200, **SETTINGS)
@given(text=mutated(CELLS_TEXT))
def test_fuzz_cell_catalog(text, tmp_path):
    path = tmp_path / "c.csv"
    path.write_bytes(_bytes_of(text))
    _load(catalog.load_cells, path)


@settings(max_examples=200, **SETTINGS)
@given(data=st.one_of(st.binary(max_size=400), st.text(max_size=400).map(_bytes_of),
                      st.binary(max_size=200).map(lambda b: DRONES_TEXT.encode()[:300] + b)))
def test_fuzz_raw_bytes(data, tmp_path):
    for loader, name in ((catalog.load_drones, "d.csv"), (catalog.load_cells, "c.csv"),
                         (propulsion.load_rotorcraft, "r.toml"), (sweep.load_spec, "s.toml")):
        path = tmp_path / name
        path.write_bytes(data)
        _load(loader, path)


# ---- TOML: random documents built from the real keys with random values ---------------
def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f'"{k}" = {_toml_value(x)}' for k, x in v.items()) + "}"
    raise TypeError(v)


scalars = st.one_of(st.booleans(), st.integers(-10**20, 10**20), st.floats(allow_nan=True),
                    st.text(alphabet=st.characters(blacklist_categories=["Cs", "Cc"]), max_size=10),
                    st.sampled_from(["bundled", "tjt", "energy", "cost", "ceil", "paper", "chain-hop", "../x.csv",
                                     "/etc/passwd", "d.csv"]))
values = st.one_of(scalars, st.lists(scalars, max_size=4), st.lists(st.lists(scalars, max_size=2), max_size=2),
                   st.dictionaries(st.sampled_from(["a", "b"]), scalars, max_size=2))
SPEC_KEYS = {table: list(keys) for table, keys in sweep.TABLES.items()}


@st.composite
def spec_documents(draw):
    tables = ["grid"] + draw(st.lists(st.sampled_from(["model", "catalogs", "run"]), max_size=3, unique=True))
    out = []
    for table in tables:
        out.append(f"[{table}]")
        keys = draw(st.lists(st.sampled_from(SPEC_KEYS.get(table, ["x"])), max_size=5, unique=True))
        for key in keys:
            if key == "distance_km" and draw(st.booleans()):
                value = draw(st.lists(st.floats(1, 500), min_size=1, max_size=3))
            else:
                value = draw(values)
            out.append(f"{key} = {_toml_value(value)}")
    return "\n".join(out) + "\n"


@st.composite
def spec_value_edits(draw):
    """The valid spec with one to three values replaced by random ones (reaches every check)."""
    lines = SPEC_TEXT.splitlines()
    keyed = [i for i, line in enumerate(lines) if "=" in line]
    for i in draw(st.lists(st.sampled_from(keyed), min_size=1, max_size=3, unique=True)):
        key = lines[i].split("=")[0].strip()
        lines[i] = f"{key} = {_toml_value(draw(values))}"
    return "\n".join(lines) + "\n"


@settings(max_examples=200, **SETTINGS)
@given(text=st.one_of(spec_value_edits(), spec_documents(), mutated(SPEC_TEXT)))
def test_fuzz_sweep_spec(text, tmp_path):
    path = tmp_path / "s.toml"
    path.write_bytes(_bytes_of(text))
    (tmp_path / "d.csv").write_text(DRONES_TEXT, encoding="utf-8")
    _load(sweep.load_spec, path)


@st.composite
def rotor_documents(draw):
    lines = ROTOR_TEXT.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        if "=" in lines[i] and draw(st.booleans()):
            key = lines[i].split("=")[0].strip()
            lines[i] = f"{key} = {_toml_value(draw(values))}"
        else:
            lines[i] = draw(st.sampled_from(["", "[x]", "junk = 1", lines[i][: len(lines[i]) // 2]]))
    return "\n".join(lines) + "\n"


@settings(max_examples=200, **SETTINGS)
@given(text=rotor_documents())
def test_fuzz_rotorcraft_catalog(text, tmp_path):
    path = tmp_path / "r.toml"
    path.write_bytes(_bytes_of(text))
    _load(propulsion.load_rotorcraft, path)
