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
