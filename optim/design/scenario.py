"""The design question of :mod:`optim.design.search`: :class:`Scenario`, its checks and the result type.

Messages name the fields of :class:`Scenario` (``distance``, ``max_tjt``), never command-line
flags; the command line maps field names to its flags (:mod:`optim.cli.design`).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from optim.errors import InputError
from optim.model import chain, node

OBJECTIVES = ("energy", "tjt", "cost")
#: Designs evaluated per n beyond which the search refuses (memory guard) [-].
MAX_DESIGNS = 50_000_000
#: Absolute tolerance on energies when checking that a hop closes [J].
ENERGY_TOLERANCE = 1e-9
#: Longest chain the search takes [m]: 1e9 km (25,000 times around the Earth), far below the lengths
#: at which hop counts stop being exact integers (1e300 km gave -2^63 drones and a wrong reason).
MAX_DISTANCE = 1e12
#: Largest top of :attr:`Scenario.resize`, a fraction of the stock battery [-]: the battery solve
#: halves [lo, hi] a fixed number of times, so a wider range (1e200) would stop far from the root.
MAX_RESIZE = 1e6
#: Sun models of :attr:`Scenario.sun`.
SUNS = ("constant", "clear-sky", "weather")
#: Panel models of :attr:`Scenario.panel_model`: ``catalog`` (the panel has the catalog's mass and
#: price per area; the design search's default) or ``paper`` (no panel mass, a flat charging-system
#: cost: how [1] computes Tables 3-9).
PANEL_MODELS = ("catalog", "paper")

def check_longest(distance):
    """Raise :class:`InputError` naming ``distance`` where a chain is longer than :data:`MAX_DISTANCE`.

    Parameters
    ----------
    distance : float
        Chain length D [m].
    """
    if distance > MAX_DISTANCE:
        raise InputError(f"got {distance:g}; allowed: at most {MAX_DISTANCE:g} m ({MAX_DISTANCE / 1e3:g} km)",
                         parameter="distance")


#: Columns of the design table returned by :func:`evaluate` (units in the names).
DESIGN_COLUMNS = {
    "drone_id": "[-] catalog id (-1 for rotorcraft entries)",
    "drone": "[-] model",
    "model_kind": "[-] datasheet | rotor",
    "cell_id": "[-] solar cell id",
    "panel_area_cm2": "[cm2] panel area",
    "panel_mass_kg": "[kg] panel mass rho_A A (0 under the paper panel model)",
    "panel_binding": "[-] what fixes the panel area: fixed (a given area), or with a continuous range "
                     "area-min, area-max, lift, mtow, hop, max-tjt, budget (see optim.design.search_panel)",
    "hops": "[-] number of drones n",
    "hop_length_km": "[km] D / n",
    "hop_limit": "[-] flight | radio: which bound sets the smallest hop count of this drone, cell and panel",
    "battery_mass_kg": "[kg] chosen battery mass",
    "battery_ratio": "[-] battery mass over the stock battery (NaN for rotor entries)",
    "battery_energy_Wh": "[Wh] E_b of the chosen battery",
    "total_mass_kg": "[kg] take-off mass (NaN where the datasheet mass is unknown and not needed)",
    "mass_margin_kg": "[kg] MTOW minus take-off mass (NaN where MTOW unknown)",
    "charge_time_h": "[h] t_c = E_b / P_panel",
    "tjt_h": "[h] total journey time D/V + (n-1) t_c",
    "cost_usd": "[USD] chain cost (NaN where the price is unknown)",
    "e_a2g_J": "[J] energy left for communication per node",
    "feasible": "[-] every constraint met",
    "binding": "[-] what fixes the battery mass (see the module docstring)",
    "status": "[-] ok | infeasible",
    "reason": "[-] the violated constraint ('' when feasible)",
}


@dataclass(frozen=True)
class Scenario:
    """One design question. SI units; see :func:`evaluate`.

    Attributes
    ----------
    distance : float
        Chain length D [m].
    payload : float
        Payload per node [kg].
    max_tjt : float or None
        Time limit [s].
    budget : float or None
        Cost limit [USD].
    min_e_a2g : float
        Least energy left for communication per node (0: the hop must close) [J].
    objective : str
        ``energy`` (maximise E_A2G), ``tjt`` or ``cost`` (minimise) [-].
    resize : tuple of float or None
        Battery mass range as fractions (lo, hi) of the stock battery; None keeps the stock
        battery [-].
    max_hops : int or None
        Upper bound on n [-].
    panel_areas : tuple of float
        Panel areas to enumerate (default the paper's 100 cm^2) [m^2].
    panel_tiles : tuple of int or None
        Alternatively numbers of cells per panel (area = tiles x cell area) [-].
    exponent : float
        Mass exponent alpha of the datasheet model [-].
    profile : str
        ``chain-hop`` or ``round-trip`` [-].
    height : float
        Climb height H [m].
    climb_speed : float
        Vertical speed V_v [m/s].
    acceleration : float
        Vertical acceleration of the rotor model [m/s^2].
    reserve : float
        Battery fraction kept in reserve [-].
    charging_system_cost : float
        Charging system per node [USD].
    battery_cost_per_Wh : float
        Battery cost (0: the battery comes with the drone) [USD/Wh].
    panel_model : str
        ``catalog`` (default): the panel weighs rho_A A and its cells cost p_A A, rho_A and p_A
        from the cell catalog (``panel_areal_density`` / ``panel_price_per_area`` of
        :func:`optim.catalog.load_cells`, derived values included) or the overrides below; the
        charging system costs ``charging_system_cost`` for the paper's 100 cm^2 panel of cell 25
        and splits into a fixed part and the per-area part (:mod:`optim.model.panel`).
        ``paper``: no panel mass and a flat ``charging_system_cost`` per node, as [1] computes
        Tables 3-9 [-].
    panel_areal_density : float or None
        Panel mass per area for every cell, overriding the catalog [kg/m^2].
    panel_price_per_area : float or None
        Cell price per area for every cell, overriding the catalog [USD/m^2].
    panel_area_range : tuple of float or None
        (lo, hi): the panel area is a continuous decision in [lo, hi], solved exactly together
        with the battery mass (:mod:`optim.design.search_panel`); replaces ``panel_areas`` [m^2].
    max_panel_area : float or None
        Largest panel a drone may carry, a user's lift limit on the panel [m^2].
    energy_density : float
        Battery specific energy used to estimate an unknown stock battery mass and for rotor
        entries (150 Wh/kg, [2]) [J/kg].
    dc_efficiency : float
        DC-DC efficiency of rotor entries [-].
    rotor_speed : float
        Cruise speed of rotor entries (25 m/s, [2]) [m/s].
    irradiance_ratio : float
        Irradiance over the 1000 W/m^2 reference (1: the paper's endless sunshine); the constant
        sun's only, 1 with a real sun (which brings its own irradiance) [-].
    hops_rule : str
        ``ceil`` or ``paper`` for the smallest hop count (see :mod:`optim.model.chain`) [-].
    sun : str
        ``constant`` (the paper's endless sunshine at ``irradiance_ratio`` x 1000 W/m^2),
        ``clear-sky`` (pvlib clear sky at ``site`` from ``start``; charging pauses at night) or
        ``weather`` (the irradiance of the ``weather`` file from ``start``) [-].
    site : tuple or None
        (latitude, longitude, altitude) for ``clear-sky`` [deg], [deg], [m].
    start : str or None
        ISO-8601 time the first drone leaves the base station, for ``clear-sky`` or ``weather`` [-].
    weather : str or None
        Weather file (EPW, TMY3, PVGIS TMY, the toolkit's CSV) or ``sand-point``, for
        ``sun="weather"`` (:mod:`optim.weather`) [-].
    start_window : tuple or None
        (first, last) dates of the starts (instead of ``start``): the TJT of every start is
        computed and designs are ranked on a quantile of it (:mod:`optim.design.robust`) [-].
    start_step : str
        ``hourly`` or ``daily`` starts in the window [-].
    quantile : float or None
        Quantile of the starts' TJT ranked on, in (0, 1] (P90 by default) [-].
    tilt, azimuth : float
        Panel orientation under a real sun, flat by default [deg].
    charge_efficiency : float
        Fraction of the panel power stored in the battery [-].
    radio_range : float or None
        Longest hop the radio link closes (None: flight range only, as in the papers) [m].
    payload_model : str
        ``speed`` (default, as ``rank``: the reading that reproduces Tables 6-7 of [1]) or
        ``time``: how the node model reads a payload, see
        :func:`optim.design.node_energy.travel_speed` [-].
    """

    distance: float = 100e3
    payload: float = 0.0
    max_tjt: float | None = None
    budget: float | None = None
    min_e_a2g: float = 0.0
    objective: str = "energy"
    resize: tuple | None = None
    max_hops: int | None = None
    panel_areas: tuple = (chain.PAPER_PANEL_AREA,)
    panel_tiles: tuple | None = None
    exponent: float = 1.0
    profile: str = "chain-hop"
    height: float = 0.0
    climb_speed: float = 4.0
    acceleration: float = 2.0
    reserve: float = 0.0
    charging_system_cost: float = chain.PAPER_CHARGING_SYSTEM_COST
    battery_cost_per_Wh: float = 0.0
    panel_model: str = "catalog"
    panel_areal_density: float | None = None
    panel_price_per_area: float | None = None
    panel_area_range: tuple | None = None
    max_panel_area: float | None = None
    energy_density: float = 150.0 * 3600.0
    dc_efficiency: float = 0.9
    rotor_speed: float = 25.0
    irradiance_ratio: float = 1.0
    hops_rule: str = "ceil"
    sun: str = "constant"
    site: tuple | None = None
    start: str | None = None
    weather: str | None = None
    start_window: tuple | None = None
    start_step: str = "hourly"
    quantile: float | None = None
    tilt: float = 0.0
    azimuth: float = 180.0
    charge_efficiency: float = 1.0
    radio_range: float | None = None
    payload_model: str = "speed"

    def check(self):
        """Raise :class:`InputError` for values out of range; return self.

        Every error names the offending field in ``InputError.parameter`` (``distance``,
        ``max_tjt``, ...), its message starting with it; a front end shows its own spelling (the
        command line's flag, :mod:`optim.cli._errors`; a sweep's spec key, :mod:`optim.sweep.spec`).
        """
        def pos(name, v, zero=False, high=None):
            if v is None or not np.isfinite(v) or (v < 0 if zero else v <= 0) or (high is not None and v > high):
                top = "" if high is None else f" and <= {high:g}"
                raise InputError(f"got {v}; allowed: a finite number {'>=' if zero else '>'} 0{top}", parameter=name)

        def choice(name, v, allowed):
            if v not in allowed:
                raise InputError(f"allowed: {'|'.join(allowed)}", parameter=name, value=f"'{v}'")
        pos("distance", self.distance)
        check_longest(self.distance)
        pos("payload", self.payload, zero=True)
        if self.max_tjt is not None:
            pos("max_tjt", self.max_tjt)
        if self.budget is not None:
            pos("budget", self.budget)
        pos("min_e_a2g", self.min_e_a2g, zero=True)
        choice("objective", self.objective, OBJECTIVES)
        if self.resize is not None:
            allowed = f"allowed (lo, hi) with 0 <= lo <= hi, 0 < hi <= {MAX_RESIZE:g}"
            if len(self.resize) != 2:
                raise InputError(allowed, parameter="resize", value=str(tuple(self.resize)))
            lo, hi = self.resize
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo <= hi and 0 < hi <= MAX_RESIZE):
                raise InputError(allowed, parameter="resize", value=f"({lo}, {hi})")
        if self.max_hops is not None and (int(self.max_hops) != self.max_hops or int(self.max_hops) < 1):
            raise InputError("allowed: an integer >= 1", parameter="max_hops", value=self.max_hops)
        if self.exponent not in node.EXPONENTS:
            raise InputError("allowed: 1 or 1.5", parameter="exponent", value=self.exponent)
        choice("profile", self.profile, node.PROFILES)
        pos("height", self.height, zero=True)
        pos("climb_speed", self.climb_speed)
        if not 0 <= self.reserve < 1:
            raise InputError("allowed: 0 <= reserve < 1", parameter="reserve", value=self.reserve)
        for name in ("charging_system_cost", "battery_cost_per_Wh"):
            pos(name, getattr(self, name), zero=True, high=chain.MAX_PRICE_USD)
        if self.panel_areal_density is not None:
            pos("panel_areal_density", self.panel_areal_density, zero=True)
        if self.panel_price_per_area is not None:
            pos("panel_price_per_area", self.panel_price_per_area, zero=True, high=chain.MAX_PRICE_USD)
        choice("panel_model", self.panel_model, PANEL_MODELS)
        name = "panel_tiles" if self.panel_tiles is not None else "panel_areas"
        areas = getattr(self, name)
        if len(areas) == 0 or any(not np.isfinite(a) or a <= 0 for a in areas):
            raise InputError("allowed: one or more values > 0", parameter=name)
        if self.max_panel_area is not None:
            pos("max_panel_area", self.max_panel_area)
        if self.panel_area_range is not None:
            lo, hi = (tuple(self.panel_area_range) + (np.nan, np.nan))[:2]
            if len(self.panel_area_range) != 2 or not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo <= hi):
                raise InputError("allowed: (lo, hi) with 0 < lo <= hi", parameter="panel_area_range",
                                 value=tuple(self.panel_area_range))
        choice("hops_rule", self.hops_rule, chain.HOP_RULES)
        choice("payload_model", self.payload_model, chain.PAYLOAD_MODELS)
        choice("sun", self.sun, SUNS)
        timed = self.start is not None or self.start_window is not None
        if self.sun == "clear-sky" and (self.site is None or not timed):
            raise InputError("needs site (latitude, longitude[, altitude]) and start (ISO 8601) or start_window",
                             parameter="sun", value="clear-sky")
        if self.sun == "weather" and (self.weather is None or not timed):
            raise InputError("needs weather (a file or sand-point) and start or start_window", parameter="sun",
                             value="weather")
        if self.sun != "constant" and self.irradiance_ratio != 1:
            raise InputError(f"scales the constant sun only; a real sun ({self.sun}) brings its own irradiance; "
                             "allowed: 1 with a real sun", parameter="irradiance_ratio", value=self.irradiance_ratio)
        if self.sun == "constant" and (self.weather is not None or self.start_window is not None):
            raise InputError("weather and start_window need a real sun (clear-sky or weather)", parameter="sun",
                             value="constant")
        if self.quantile is not None:
            from optim.weather import check_quantile

            check_quantile(self.quantile)
        if not (np.isfinite(self.tilt) and 0 <= self.tilt <= 180):
            raise InputError("allowed: 0 to 180 deg", parameter="tilt", value=self.tilt)
        if not (np.isfinite(self.azimuth) and 0 <= self.azimuth <= 360):
            raise InputError("allowed: 0 to 360 deg", parameter="azimuth", value=self.azimuth)
        if self.radio_range is not None:
            pos("radio_range", self.radio_range)
        if not 0 < self.charge_efficiency <= 1:
            raise InputError("allowed: 0 < value <= 1", parameter="charge_efficiency", value=self.charge_efficiency)
        return self


@dataclass
class SearchResult:
    """Outcome of :func:`search`.

    Attributes
    ----------
    designs : pandas.DataFrame
        Every evaluated design (:data:`DESIGN_COLUMNS`) [-].
    best : pandas.DataFrame
        The feasible designs ordered by the objective (best first) [-].
    skipped : pandas.DataFrame
        Catalog drones left out, with the reason (columns drone_id, drone, reason) [-].
    scenario : Scenario
        The question asked [-].
    notes : list of str
        Remarks of the search, one line each (today the note a typical-year weather file carries) [-].
    """

    designs: object
    best: object
    skipped: object
    scenario: Scenario
    notes: list = field(default_factory=list)


