"""The radio keywords of the public API: heights, link model, relay factor and the link budget's overrides.

Part of :mod:`optim.api` (split from it): the checks name the keyword at fault with the ranges of
the command line's flags, and :func:`radio_options` turns the keywords into the arguments of
:func:`optim.design.ranking.rank_drones`. Only the standard library is imported at start-up.
"""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.errors import InputError

RADIO_OVERRIDES = (("fade_margin_db", "fade_margin_dB", 1.0), ("required_snr_db", "required_snr_dB", 1.0),
                    ("noise_figure_db", "noise_figure_dB", 1.0), ("frequency_mhz", "frequency", 1e6),
                    ("bandwidth_khz", "bandwidth", 1e3))


def check_radio(antenna_height_m, hover_height_m, link_model=None, overrides=None, relay_factor=None):
    """Raise :class:`InputError` naming the keyword for a bad height, link model, relay factor or link-budget
    keyword, with the ranges of the command line's flags [-]."""
    import math

    from optim.model import radio as radio_model

    def check(name, value, low, high, low_open=False, unit=""):
        if value is None:
            return
        if not (math.isfinite(value) and (value > low if low_open else value >= low) and value <= high):
            raise InputError(f"got {value:g}{unit}, allowed: a finite number {'>' if low_open else '>='} {low:g} and "
                             f"<= {high:g}{unit}", parameter=name)

    # a landed antenna may sit on the ground (0 m: a two-ray link then closes at no distance, which
    # require_range says); a relay hovering at 0 m is landed, with hover power paid: refused, as --hover-height is
    for name, value, above in (("antenna_height_m", antenna_height_m, False), ("hover_height_m", hover_height_m, True)):
        if value is not None and not (math.isfinite(value) and (value > 0 if above else value >= 0)):
            raise InputError(f"got {value:g}, allowed: a finite height {'>' if above else '>='} 0", parameter=name)
        check(name, value, 0.0, radio_model.MAX_RADIO_HEIGHT, low_open=above, unit=" m")
    if link_model is not None:
        from optim.model.propagation import LINK_MODELS

        if link_model not in LINK_MODELS:
            raise InputError(f"allowed: {'|'.join(LINK_MODELS)}", parameter="link_model", value=f"'{link_model}'")
    check("relay_factor", relay_factor, 0.0, 1.0, low_open=True)
    overrides = overrides or {}
    db = radio_model.MAX_LINK_DB
    for name, low in (("fade_margin_db", 0.0), ("noise_figure_db", 0.0), ("required_snr_db", -db)):
        check(name, overrides.get(name), low, db, unit=" dB")
    check("frequency_mhz", overrides.get("frequency_mhz"), radio_model.MIN_FREQUENCY / 1e6,
          radio_model.MAX_FREQUENCY / 1e6, unit=" MHz")
    check("bandwidth_khz", overrides.get("bandwidth_khz"), 0.0, radio_model.MAX_FREQUENCY / 1e3, low_open=True,
          unit=" kHz")


def check_bandwidth(module, bandwidth_khz):
    """Refuse a noise bandwidth whose Shannon SNR 2^(R/B) - 1 for the module's data rate R is infinite [-]."""
    from optim.model.radio import MAX_RATE_PER_HZ

    if module.data_rate > MAX_RATE_PER_HZ * module.bandwidth:
        raise InputError(f"got {bandwidth_khz:g} kHz: the Shannon SNR 2^(R/B) - 1 of the {module.data_rate:g} bit/s "
                         f"data rate overflows; allowed: >= {module.data_rate / MAX_RATE_PER_HZ / 1e3:g} kHz",
                         parameter="bandwidth_khz")


def one_radio_bound(radio, radio_range_km):
    """Refuse a fixed radio range beside a link budget (the hop has one radio bound, as the CLI says) or one longer
    than the longest chain (1e308 km overflowed to 'got inf') [-]."""
    if radio_range_km is not None and radio:
        raise InputError("and {radio}: give one of them", parameter="radio_range_km", refs=("radio",))
    from optim.design.scenario import MAX_DISTANCE

    if radio_range_km is not None and radio_range_km > MAX_DISTANCE / 1e3:
        raise InputError(f"got {radio_range_km:g} km, allowed: a finite length > 0 and <= {MAX_DISTANCE / 1e3:g} km "
                         "(the longest chain)", parameter="radio_range_km")


def radio_options(radio, radio_range_km, relay, antenna_height_m, hover_height_m, link_model, relay_factor, overrides):
    """Keyword arguments of :func:`optim.design.ranking.rank_drones` for the radio [-]."""
    import dataclasses

    one_radio_bound(radio, radio_range_km)
    hover = DEFAULTS["hover_height_m"] if hover_height_m is None else hover_height_m
    hop = None if radio_range_km is None else radio_range_km * 1e3
    if radio is None:
        budget_only = dict(overrides, antenna_height_m=antenna_height_m, link_model=link_model,
                           relay_factor=relay_factor)
        if relay == "ground":
            budget_only["hover_height_m"] = hover_height_m
        given = [name for name, value in budget_only.items() if value is not None]
        if given:
            raise InputError("applies to the link budget: add {radio} MODULE|default", parameter=given[0],
                             refs=("radio",))
        return {"max_hop_length": hop, "relay": relay, "hover_height": hover}
    check_radio(antenna_height_m, hover_height_m, link_model, overrides, relay_factor)
    from optim.model import radio as radio_model

    module = radio_model.radio_module(radio)
    changes = {fld: overrides[name] * scale for name, fld, scale in RADIO_OVERRIDES if overrides.get(name) is not None}
    if changes:
        module = dataclasses.replace(module, **changes)
    if overrides.get("bandwidth_khz") is not None:
        check_bandwidth(module, overrides["bandwidth_khz"])
    return {"max_hop_length": hop, "radio": module, "relay": relay,
            "antenna_height": DEFAULTS["antenna_height_m"] if antenna_height_m is None else antenna_height_m,
            "hover_height": hover, "link_model": link_model,
            "relay_factor": DEFAULTS["relay_factor"] if relay_factor is None else relay_factor}


def link_budget_only(relay, antenna_height_m, hover_height_m):
    """Refuse the keywords of the link budget without ``radio``: the design search would ignore them [-]."""
    budget_only = {"relay": None if relay == "ground" else relay, "antenna_height_m": antenna_height_m,
                   "hover_height_m": hover_height_m}
    for name, value in budget_only.items():
        if value is not None:
            raise InputError("applies to the link budget: add {radio} MODULE|default", parameter=name,
                             value=value, refs=("radio",))
