"""A sweep spec given as a dict takes what researchers build grids with: numpy scalars and 1-D arrays,
as the Python numbers and lists they hold (the same TOML, so the same hash and the same sweep)."""

import numpy as np
import pytest

import optim
from optim.api_run import load_sweep_spec, spec_to_toml
from optim.errors import InputError

LISTS = {"grid": {"distance_km": [20, 40], "payload_kg": [0.0, 0.1], "max_tjt_h": [48]},
         "model": {"objective": "tjt", "charging_cost_usd": 100.0},
         "catalogs": {"drone_ids": [3, 6], "cell_ids": [25]}}
NUMPY = {"grid": {"distance_km": np.arange(20, 60, 20), "payload_kg": np.linspace(0.0, 0.1, 2),
                  "max_tjt_h": [np.int64(48)]},
         "model": {"objective": "tjt", "charging_cost_usd": np.float64(100.0)},
         "catalogs": {"drone_ids": np.array([3, 6], dtype=np.int32), "cell_ids": [np.uint8(25)]}}


def test_a_numpy_spec_is_the_list_spec_its_toml_and_its_hash():
    """Before: ``got ndarray; allowed: a number, string, bool or list`` and ``got int64``; np.float64 (a float)
    was written as ``np.float64(100.0)``, no TOML."""
    assert spec_to_toml(NUMPY) == spec_to_toml(LISTS)
    a, b = load_sweep_spec(NUMPY), load_sweep_spec(LISTS)
    assert a.sha256 == b.sha256 and a.canonical == b.canonical
    for value, plain in ((np.array(20), 20), (np.float32(0.5), 0.5), (np.bool_(True), True), (np.str_("tjt"), "tjt")):
        assert spec_to_toml({"model": {"k": value}}) == spec_to_toml({"model": {"k": plain}})


def test_a_numpy_sweep_resumes_as_the_list_sweep(tmp_path):
    """A run of the list spec, resumed with its numpy twin, is the same sweep: every chunk kept."""
    first = optim.run_sweep(LISTS, tmp_path / "out")
    again = optim.run_sweep(NUMPY, tmp_path / "out", resume=True)
    assert again.manifest["sha256"] == first.manifest["sha256"]
    assert again.manifest["counts"]["chunks_kept"] == again.manifest["counts"]["chunks"] > 0


@pytest.mark.parametrize("value, got", [
    (np.zeros((2, 2)), "2-D ndarray"), (np.float64(5.0) + 1j, "complex128"),
    (np.datetime64("2025-01-01"), "datetime64"), ([np.timedelta64(1, "D")], "timedelta64"),
    (np.array([None], dtype=object), "NoneType"), ({"a": 1}, "dict"),
])
def test_other_values_are_refused_in_one_line(tmp_path, value, got):
    with pytest.raises(InputError) as info:
        optim.run_sweep({"grid": {"distance_km": value}}, tmp_path / "out")
    assert info.value.parameter == "spec['grid']['distance_km']"
    assert str(info.value) == (f"spec['grid']['distance_km']: got {got}; allowed: a number, string, bool or list "
                               "(numpy scalars and 1-D arrays too)")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("call, parameter, message", [
    (lambda out: optim.run_sweep(5, out), "spec",
     "spec: got int; allowed: a TOML spec file (a path), its tables as a dict or an optim.sweep.Spec"),
    (lambda out: optim.run_sweep(LISTS, None), "out", "out: got NoneType; allowed: an output folder (a path)"),
    (lambda out: optim.run_sweep(LISTS, out, figures="no"), "figures", "figures: got 'no'; allowed: True or False"),
    (lambda out: optim.run_sweep(LISTS, out, resume=1), "resume", "resume: got 1; allowed: True or False"),
    (lambda out: optim.run_sweep(LISTS, out, engine="dask", workers="2"), "workers",
     "workers '2': allowed: an integer >= 1"),
])
def test_run_sweep_refuses_what_it_cannot_take_in_one_line(tmp_path, call, parameter, message):
    """Before: AttributeError: 'int' object has no attribute 'kernel' (spec=5), TypeError: expected str ... not
    NoneType (out=None), '<' not supported between 'str' and 'int' (workers="2"); figures="no" drew the figures."""
    with pytest.raises(InputError) as info:
        call(tmp_path / "out")
    assert (info.value.parameter, str(info.value)) == (parameter, message)
    assert not (tmp_path / "out").exists()


def test_run_sweep_names_the_keyword_meant():
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'resum' \(did you mean 'resume'\?\)"):
        optim.run_sweep(LISTS, "never", resum=True)


@pytest.mark.parametrize("spec, needle", [
    ({"grid": {"distance km": [50]}}, "spec: [grid] distance km: unknown key (did you mean 'distance_km'?)"),
    ({"grid a": {"distance_km": [50]}}, "spec: [grid a]: unknown table (did you mean 'grid'?)"),
    ({"grid": {"distance_km": [50], 'pay"load': [0]}}, "spec: [grid] pay\"load: unknown key (did you mean 'payload_kg'?)"),
])
def test_a_dict_key_toml_cannot_spell_bare_is_an_unknown_key(tmp_path, spec, needle):
    """Before: 'spec: not valid TOML: Expected '=' after a key' (about a file the user never wrote)."""
    with pytest.raises(InputError) as info:
        optim.run_sweep(spec, tmp_path / "out")
    assert str(info.value).startswith(needle), info.value
