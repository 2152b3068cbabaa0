"""The design question of :mod:`optim.design.search`: :class:`Scenario`, its checks and the result type.

Messages name the fields of :class:`Scenario` (``distance``, ``max_tjt``), never command-line
flags; the command line maps field names to its flags (:mod:`optim.cli.design`).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772.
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
#: Sun models of :attr:`Scenario.sun`.
SUNS = ("constant", "clear-sky", "weather")

#: Columns of the design table returned by :func:`evaluate` (units in the names).
DESIGN_COLUMNS = {
    "drone_id": "[-] catalog id (-1 for rotorcraft entries)",
    "drone": "[-] model",
    "model_kind": "[-] datasheet | rotor",
    "cell_id": "[-] solar cell id",
    "panel_area_cm2": "[cm2] panel area",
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
        Least energy left for communication per node [J] (0: the hop must close).
    objective : str
        ``energy`` (maximise E_A2G), ``tjt`` or ``cost`` (minimise).
    resize : tuple of float or None
        Battery mass range as fractions (lo, hi) of the stock battery; None keeps the stock battery.
    max_hops : int or None
        Upper bound on n [-].
    panel_areas : tuple of float
        Panel areas to enumerate [m^2] (default the paper's 100 cm^2).
    panel_tiles : tuple of int or None
        Alternatively numbers of cells per panel [-] (area = tiles x cell area).
    exponent : float
        Mass exponent alpha of the datasheet model [-].
    profile : str
        ``chain-hop`` or ``round-trip``.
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
        Battery cost [USD/Wh] (0: the battery comes with the drone).
    panel_areal_density : float
        Panel mass per area where the cell catalog gives none [kg/m^2] (0: no source gives one
        for the bundled cells, so the panel mass is not counted, as in the papers).
    panel_price_per_area : float
        Panel price per area where the cell catalog gives none [USD/m^2] (0, as above).
    energy_density : float
        Battery specific energy used to estimate an unknown stock battery mass and for rotor
        entries [J/kg] (150 Wh/kg, [2]).
    dc_efficiency : float
        DC-DC efficiency of rotor entries [-].
    rotor_speed : float
        Cruise speed of rotor entries [m/s] (25 m/s, [2]).
    irradiance_ratio : float
        Irradiance over the 1000 W/m^2 reference [-] (1: the paper's endless sunshine).
    hops_rule : str
        ``ceil`` or ``paper`` for the smallest hop count (see :mod:`optim.model.chain`).
    sun : str
        ``constant`` (the paper's endless sunshine at ``irradiance_ratio`` x 1000 W/m^2) or
        ``clear-sky`` (pvlib clear sky at ``site`` from ``start``; charging pauses at night).
    site : tuple or None
        (latitude [deg], longitude [deg], altitude [m]) for ``clear-sky``.
    start : str or None
        ISO-8601 time the first drone leaves the base station, for ``clear-sky`` or ``weather``.
    weather : str or None
        Weather file (EPW, TMY3, PVGIS TMY, the toolkit's CSV) or ``sand-point``, for
        ``sun="weather"`` (:mod:`optim.weather`).
    start_window : tuple or None
        (first, last) dates of the starts (instead of ``start``): the TJT of every start is
        computed and designs are ranked on a quantile of it (:mod:`optim.design.robust`).
    start_step : str
        ``hourly`` or ``daily`` starts in the window.
    quantile : float or None
        Quantile of the starts' TJT ranked on, in (0, 1] (P90 by default) [-].
    tilt, azimuth : float
        Panel orientation under a real sun, flat by default [deg].
    charge_efficiency : float
        Fraction of the panel power stored in the battery [-].
    radio_range : float or None
        Longest hop the radio link closes [m] (None: flight range only, as in the papers).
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
    panel_areal_density: float = 0.0
    panel_price_per_area: float = 0.0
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

        Every message starts with the name of the offending field (``distance``, ``max_tjt``, ...);
        a front end maps it to its own spelling (:data:`optim.cli.design.FIELD_FLAGS`).
        """
        def pos(name, v, zero=False):
            if v is None or not np.isfinite(v) or (v < 0 if zero else v <= 0):
                raise InputError(f"{name}: got {v}; allowed: a finite number {'>=' if zero else '>'} 0")
        pos("distance", self.distance)
        pos("payload", self.payload, zero=True)
        if self.max_tjt is not None:
            pos("max_tjt", self.max_tjt)
        if self.budget is not None:
            pos("budget", self.budget)
        pos("min_e_a2g", self.min_e_a2g, zero=True)
        if self.objective not in OBJECTIVES:
            raise InputError(f"objective '{self.objective}': allowed: {'|'.join(OBJECTIVES)}")
        if self.resize is not None:
            lo, hi = self.resize
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo <= hi and hi > 0):
                raise InputError(f"resize ({lo}, {hi}): allowed (lo, hi) with 0 <= lo <= hi, hi > 0")
        if self.max_hops is not None and int(self.max_hops) < 1:
            raise InputError(f"max_hops {self.max_hops}: allowed: an integer >= 1")
        if self.exponent not in node.EXPONENTS:
            raise InputError(f"exponent {self.exponent}: allowed: 1 or 1.5")
        if self.profile not in node.PROFILES:
            raise InputError(f"profile '{self.profile}': allowed: {'|'.join(node.PROFILES)}")
        pos("height", self.height, zero=True)
        pos("climb_speed", self.climb_speed)
        if not 0 <= self.reserve < 1:
            raise InputError(f"reserve {self.reserve}: allowed: 0 <= reserve < 1")
        for name in ("charging_system_cost", "battery_cost_per_Wh", "panel_areal_density", "panel_price_per_area"):
            pos(name, getattr(self, name), zero=True)
        name = "panel_tiles" if self.panel_tiles is not None else "panel_areas"
        areas = getattr(self, name)
        if len(areas) == 0 or any(not np.isfinite(a) or a <= 0 for a in areas):
            raise InputError(f"{name}: allowed: one or more values > 0")
        if self.hops_rule not in chain.HOP_RULES:
            raise InputError(f"hops_rule '{self.hops_rule}': allowed: {'|'.join(chain.HOP_RULES)}")
        if self.payload_model not in chain.PAYLOAD_MODELS:
            raise InputError(f"payload_model '{self.payload_model}': allowed: {'|'.join(chain.PAYLOAD_MODELS)}")
        if self.sun not in SUNS:
            raise InputError(f"sun '{self.sun}': allowed: {'|'.join(SUNS)}")
        timed = self.start is not None or self.start_window is not None
        if self.sun == "clear-sky" and (self.site is None or not timed):
            raise InputError("sun clear-sky: needs site (latitude, longitude[, altitude]) and start (ISO 8601) "
                             "or start_window")
        if self.sun == "weather" and (self.weather is None or not timed):
            raise InputError("sun weather: needs weather (a file or sand-point) and start or start_window")
        if self.sun == "constant" and (self.weather is not None or self.start_window is not None):
            raise InputError("sun constant: weather and start_window need a real sun (clear-sky or weather)")
        if self.quantile is not None:
            from optim.weather import check_quantile

            check_quantile(self.quantile)
        if not (np.isfinite(self.tilt) and 0 <= self.tilt <= 180):
            raise InputError(f"tilt {self.tilt}: allowed: 0 to 180 deg")
        if not (np.isfinite(self.azimuth) and 0 <= self.azimuth <= 360):
            raise InputError(f"azimuth {self.azimuth}: allowed: 0 to 360 deg")
        if self.radio_range is not None:
            pos("radio_range", self.radio_range)
        if not 0 < self.charge_efficiency <= 1:
            raise InputError(f"charge_efficiency {self.charge_efficiency}: allowed: 0 < value <= 1")
        return self


@dataclass
class SearchResult:
    """Outcome of :func:`search`.

    Attributes
    ----------
    designs : pandas.DataFrame
        Every evaluated design (:data:`DESIGN_COLUMNS`).
    best : pandas.DataFrame
        The feasible designs ordered by the objective (best first).
    skipped : pandas.DataFrame
        Catalog drones left out, with the reason (columns drone_id, drone, reason).
    scenario : Scenario
        The question asked.
    """

    designs: object
    best: object
    skipped: object
    scenario: Scenario
    notes: list = field(default_factory=list)


