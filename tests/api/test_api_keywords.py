"""Errors in the API's words (optim/api_keywords.py): the keyword the user gave, the value in its unit."""

from __future__ import annotations

import pytest

import optim
from optim.api_keywords import FIELD_KEYWORDS, in_keywords
from optim.errors import InputError


@pytest.mark.parametrize("call, message", [
    (lambda: optim.rank_drones(distance_km=-1), "distance_km: allowed: a finite length > 0"),
    (lambda: optim.rank_drones(payload_kg=-0.1), "payload_kg: allowed: a finite mass >= 0"),
    (lambda: optim.rank_drones(max_tjt_h=-1), "max_tjt_h: got -1, allowed: a finite number > 0"),
    (lambda: optim.rank_drones(budget_usd=float("nan")), "budget_usd: got nan, allowed: a finite number > 0"),
    (lambda: optim.rank_drones(radio_range_km=0), "radio_range_km: got 0, allowed: a finite length > 0"),
    (lambda: optim.rank_drones(sort="fast"), "sort 'fast': allowed: tjt|cost"),
    (lambda: optim.select_drone(payload_kg=0.2, max_tjt_h=-3), "max_tjt_h: got -3, allowed: a finite number > 0"),
    (lambda: optim.select_drone(payload_kg=0.2, budget_usd=-3), "budget_usd: got -3, allowed: a finite number > 0"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=-5), "distance_km -5: allowed: a finite number > 0"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=5, irradiance_w_m2=-5),
     "irradiance_w_m2: got -5, allowed: a finite number > 0 W/m2"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=5, panel_area_cm2=-5),
     "panel_area_cm2: allowed: a finite number > 0"),
    (lambda: optim.run_design(min_energy_kj=-2.5), "min_energy_kj: got -2.5; allowed: a finite number >= 0"),
])
def test_api_errors_name_the_keyword_in_its_unit(call, message):
    """Before: ``distance -5000: ...`` (m), ``max_tjt: got -10800, ...`` (s), no ``parameter``."""
    from optim.cli._errors import describe, flag_for

    with pytest.raises(InputError) as info:
        call()
    assert str(info.value) == message
    keyword = message.split(":")[0].split(" ")[0]
    assert info.value.parameter == keyword
    assert describe(info.value).startswith(flag_for(keyword))


def test_rank_and_select_refuse_limits_that_are_not_positive():
    """A time limit of -3 h used to pass: every drone 'missed' it (Step 3 'no drone within -3 h')."""
    for limit in (0, -3, float("inf"), float("nan")):
        with pytest.raises(InputError, match="^max_tjt_h: got "):
            optim.rank_drones(max_tjt_h=limit)
        with pytest.raises(InputError, match="^budget_usd: got "):
            optim.select_drone(budget_usd=limit)


@pytest.mark.parametrize("field, keyword, si, unit", [
    ("max_tjt", "max_tjt_h", -7200.0, "-2"), ("distance", "distance_km", 2500.0, "2.5"),
    ("panel_areas", "panel_area_cm2", 0.0125, "125"), ("min_e_a2g", "min_energy_kj", 1500.0, "1.5"),
])
def test_the_quoted_value_is_converted_back_to_the_keyword_unit(field, keyword, si, unit):
    assert FIELD_KEYWORDS[field][0] == keyword
    got = in_keywords(InputError(f"got {si}; allowed: x", parameter=field))
    assert (got.parameter, str(got)) == (keyword, f"{keyword}: got {unit}; allowed: x")
    shown = in_keywords(InputError("allowed: x", parameter=field, value=(si, 2 * si)))
    assert str(shown) == f"{keyword} ({unit}, {float(unit) * 2:g}): allowed: x"


def test_errors_naming_no_field_pass_unchanged():
    for exc in (InputError("catalogs/d.csv:4: speed_kmh: empty"), InputError("x", parameter="distance_km"),
                InputError("needs {radio}", parameter="distance_km", refs=("radio",))):
        assert in_keywords(exc) is exc


def test_an_error_with_refs_naming_a_field_names_its_keyword():
    """Before: an error whose refs name no field passed unchanged even when its parameter is one, so
    ``run_design(charging_cost_usd=0.01)`` read ``charging_system_cost 0.01: ...``."""
    from optim.cli._errors import describe

    got = in_keywords(InputError("needs {radio}", parameter="distance", value=2500.0, refs=("radio",)))
    assert (got.parameter, got.refs, str(got)) == ("distance_km", ("radio",), "distance_km 2.5: needs radio")
    with pytest.raises(InputError) as info:
        optim.run_design(charging_cost_usd=0.01)
    assert info.value.parameter == "charging_cost_usd"
    assert str(info.value).startswith("charging_cost_usd 0.01: below the cells of the paper's 100 cm2 panel")
    assert str(info.value).endswith("allowed: at least that, or panel_model paper")
    assert describe(info.value).startswith("--charging-cost 0.01: ") and describe(info.value).endswith(
        "--panel-model paper")


def test_run_design_refuses_a_misspelt_keyword_and_a_top_below_one():
    import numpy as np

    with pytest.raises(TypeError, match=r"^run_design\(\) got an unexpected keyword argument 'distnce_km' "
                                        r"\(did you mean 'distance_km'\?\)$"):
        optim.run_design(distnce_km=42)
    for top in (0, -1, 2.5, True):
        with pytest.raises(InputError, match=f"^top {top}: allowed: an integer >= 1$"):
            optim.run_design(top=top)
    assert len(optim.run_design(top=np.int64(3)).best) == 3


@pytest.mark.parametrize("name, call, closest", [
    ("rank_drones", {"distanc_km": 42}, "distance_km"),
    ("select_drone", {"payload_gk": 0.2}, "payload_kg"),
    ("optimise_battery", {"heigth_m": 100}, "height_m"),
    ("simulate_chain", {"drone": 24, "cell": 25, "distanc_km": 4}, "distance_km"),
    ("query_sweep", {"folder": "x", "sqll": "select 1"}, "sql"),
    ("write_report", {"folder": "x", "max_point": 5}, "max_points"),
])
def test_a_misspelt_keyword_names_the_closest_one(name, call, closest):
    """Python 3.11's TypeError names no close match; every keyword-checked API function does, as run_design did."""
    misspelt = next(k for k in call if k not in ("drone", "cell", "folder"))
    with pytest.raises(TypeError, match=rf"^{name}\(\) got an unexpected keyword argument '{misspelt}' "
                                        rf"\(did you mean '{closest}'\?\)$"):
        getattr(optim, name)(**call)


def test_a_keyword_far_from_every_one_is_named_alone():
    with pytest.raises(TypeError, match=r"^rank_drones\(\) got an unexpected keyword argument 'zzz'$"):
        optim.rank_drones(zzz=1)


@pytest.mark.parametrize("kwargs, message, flags", [
    ({"objective": "energy"}, "objective energy: unbounded in the number of drones (shorter hops always leave more "
     "energy); give max_tjt_h, budget_usd or max_hops", "give --max-tjt, --budget or --max-hops"),
    ({"panel_area_range_cm2": (5, 100), "panel_tiles": [1, 2]}, "panel_area_range_cm2: the exact panel solve needs "
     "no panel_tiles; allowed: those, or discrete panel_area_cm2", "or discrete --panel-area"),
])
def test_errors_that_refer_to_other_fields_name_their_keywords(kwargs, message, flags):
    """Before: ``give max_tjt, budget or max_hops`` and ``panel_area_range: ... discrete panel_areas``,
    the design layer's SI fields, because an error with refs passed the translation unchanged."""
    from optim.cli._errors import describe

    with pytest.raises(InputError) as info:
        optim.run_design(**kwargs)
    assert str(info.value) == message
    assert describe(info.value).endswith(flags)


@pytest.mark.parametrize("call, message", [
    (lambda: optim.optimise_battery(height_m="100"), "height_m '100': allowed: a number or a list of numbers"),
    (lambda: optim.optimise_battery(height_m=[100, "300"]),
     "height_m [100, '300']: allowed: a number or a list of numbers"),
    (lambda: optim.optimise_battery(dc_efficiency="0.9"), "dc_efficiency '0.9': allowed: a number"),
    (lambda: optim.select_drone(max_tjt_h=None), "max_tjt_h None: allowed: a number"),
    (lambda: optim.rank_drones(distance_km="42"), "distance_km '42': allowed: a number"),
    (lambda: optim.rank_drones(payload_kg=True), "payload_kg True: allowed: a number"),
    (lambda: optim.rank_drones(max_tjt_h="48"), "max_tjt_h '48': allowed: a number or None"),
    (lambda: optim.rank_drones(panel_area_cm2=[100, 400]), "panel_area_cm2 [100, 400]: allowed: a number"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=100, airborne="2"),
     "airborne '2': allowed: an integer >= 1 or None"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km="100"), "distance_km '100': allowed: a number"),
    (lambda: optim.run_design(panel_area_cm2=[100, "400"]),
     "panel_area_cm2 [100, '400']: allowed: a number or a list of numbers or None"),
    (lambda: optim.run_design(resize_battery="0.5:2"),
     "resize_battery '0.5:2': allowed: (lo, hi), two numbers or None"),
    (lambda: optim.run_design(max_hops="3"), "max_hops '3': allowed: an integer >= 1 or None"),
    (lambda: optim.run_design(reserve="0.1"), "reserve '0.1': allowed: a number"),
])
def test_a_number_given_as_text_bool_or_none_is_refused_naming_the_keyword(call, message):
    """Before: ``height_m="100"`` was iterated into heights 1, 0, 0 (``height_m: got 0``), ``max_tjt_h=None``
    of select_drone, ``distance_km='42'`` and ``airborne='2'`` gave raw TypeErrors from deep inside, and
    ``payload_kg=True`` was silently 1 kg."""
    from optim.cli._errors import describe, flag_for

    with pytest.raises(InputError) as info:
        call()
    assert str(info.value) == message
    assert info.value.parameter == message.split(" ")[0]
    assert describe(info.value).startswith(flag_for(info.value.parameter))


def test_numbers_sequences_and_none_still_pass_where_allowed():
    import numpy as np

    assert len(optim.optimise_battery(height_m=[100, 300])) == 2
    assert len(optim.optimise_battery(height_m=np.float64(100.0))) == 1
    assert len(optim.rank_drones(max_tjt_h=None, distance_km=np.int64(42))) > 0
    assert len(optim.run_design(panel_area_cm2=[100, 400], top=2).best) == 2
    assert optim.simulate_chain(drone=24, cell=25, distance_km=100, airborne=None).summary["airborne_limit"] >= 1


def test_a_bad_clear_sky_model_is_named_as_such():
    """Before: ``site: '60,25': site model 'x': ...`` blamed the site."""
    with pytest.raises(InputError) as info:
        optim.simulate_chain(drone=24, cell=25, distance_km=100, sun="clear-sky", site="60,25",
                             start="2025-06-01T06:00Z", clear_sky_model="x")
    assert str(info.value) == "clear_sky_model 'x': allowed: ineichen|haurwitz|simplified_solis"


@pytest.mark.parametrize("call, message", [
    (lambda: optim.run_design(start="2025-06-01T00:00Z"), "start: only with sun clear-sky or weather"),
    (lambda: optim.run_design(site="60,25"), "site: only with sun clear-sky"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=100, start="2025-06-01T00:00Z"),
     "start: only with sun clear-sky, series or weather"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=100, site="60,25"), "site: only with sun clear-sky"),
])
def test_a_start_under_the_constant_sun_is_named_as_the_start(call, message):
    """Before: a start under the constant sun blamed ``site`` (which the user never gave)."""
    with pytest.raises(InputError) as info:
        call()
    assert str(info.value) == message and info.value.parameter == message.split(":")[0]


def test_a_fractional_airborne_names_the_keyword():
    """Before: ``airborne_limit 2.5: ...``, the simulator's field, with no parameter."""
    for call in (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=100, airborne=2.5),
                 lambda: optim.run_design(tjt="simulated", airborne=2.5, top=2)):
        with pytest.raises(InputError) as info:
            call()
        assert (str(info.value), info.value.parameter) == ("airborne 2.5: allowed: an integer >= 1", "airborne")
    with pytest.raises(InputError, match=r"^airborne inf: allowed: an integer >= 1$"):  # was a raw OverflowError
        optim.simulate_chain(drone=24, cell=25, distance_km=100, airborne=float("inf"))


@pytest.mark.parametrize("site", [("a", 18.4), (45,), (45, 10, 0, 5), 45.0])
@pytest.mark.parametrize("call", ["run_design", "simulate_chain"])
def test_a_bad_site_tuple_is_one_input_error_naming_site(call, site):
    """run_design raised a bare ValueError ('not enough values to unpack') or ignored a fourth value."""
    kw = dict(drone=24, cell=25) if call == "simulate_chain" else dict(top=1)
    with pytest.raises(InputError) as info:
        getattr(optim, call)(distance_km=50, sun="clear-sky", site=site, start="2025-06-21T06:00Z", **kw)
    assert info.value.parameter == "site" and "LAT,LON" in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("site", [(-33.9, 18.4), [-33.9, 18.4, 10.0]])
def test_a_site_tuple_reaches_simulate_as_run_design(site):
    """simulate_chain refused ``site=(lat, lon)`` ('(45, 10)': allowed: LAT,LON), which run_design takes."""
    text = ",".join(map(str, site))
    kw = dict(drone=24, cell=25, distance_km=50, sun="clear-sky", start="2025-06-21T06:00Z")
    assert optim.simulate_chain(site=site, **kw).summary == optim.simulate_chain(site=text, **kw).summary
