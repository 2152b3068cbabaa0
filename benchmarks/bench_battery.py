"""Benchmark: vectorised optimum battery mass versus a general NLP solver per instance.

``run(small=False)`` returns rows ``{"name", "toolkit_s", "baseline", "baseline_s", "ratio",
"n", "note"}``; times are per instance (median of several runs), ``ratio`` is
baseline_s / toolkit_s.

- ``battery-bisection``: :func:`optim.design.battery.bisection` (Algorithm 1 + Newton polish) over
  10^6 random missions (10^4 with ``small``) against CasADi/IPOPT on the exact model, one
  instance at a time, on the first 200 (10) of them; the note gives max |delta m_b|.
- ``battery-approx``: Eq. 14 vectorised against the cvxpy/Clarabel QP of Eq. 13 per instance.

Random missions: H 50-600 m, D 10-60 km, V 10-30 m/s, m0 2-10 kg (seed 2026), the other
settings of the battery paper's section IV.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)


def _missions(n, seed=2026):
    import numpy as np

    from optim.design.battery import Mission

    rng = np.random.default_rng(seed)
    return Mission(height=rng.uniform(50.0, 600.0, n), distance=rng.uniform(10e3, 60e3, n),
                   speed=rng.uniform(10.0, 30.0, n), airframe_mass=rng.uniform(2.0, 10.0, n))


def run(small=False):
    """Run the battery benchmarks.

    Parameters
    ----------
    small : bool
        10^4 vectorised and 10 solver instances instead of 10^6 and 200 [-].

    Returns
    -------
    list of dict
        Benchmark rows (times per instance [s]).
    """
    import numpy as np

    from optim.design import battery

    n_vec = 10_000 if small else 1_000_000
    n_solver = 10 if small else 200
    repeats = 3
    missions = _missions(n_vec)
    first = battery.Mission(**{k: getattr(missions, k)[:n_solver] for k in (
        "height", "airframe_mass", "distance", "speed", "climb_speed", "acceleration", "energy_density",
        "efficiency", "min_battery_mass", "max_battery_mass")})

    t_vec, vec = median_time(lambda: battery.bisection(missions), repeats)
    t_ipopt, ref = median_time(lambda: battery.ipopt(first), repeats)
    dm = np.abs(vec.battery_mass[:n_solver] - ref.battery_mass)
    bounds = int(np.count_nonzero(vec.at_bound != ""))
    rows = [{
        "name": "battery-bisection",
        "toolkit_s": t_vec / n_vec,
        "baseline": "CasADi/IPOPT, one instance at a time (solver built once per call)",
        "baseline_s": t_ipopt / n_solver,
        "ratio": (t_ipopt / n_solver) / (t_vec / n_vec),
        "n": n_vec,
        "note": (f"max |dm_b| = {np.nanmax(dm):.2e} kg over {n_solver} instances; "
                 f"{bounds} of {n_vec} optima at a bound; {np.count_nonzero(ref.status != 'optimal') - np.count_nonzero(ref.status == 'infeasible')} IPOPT failures"),
    }]

    t_eq14, eq14 = median_time(lambda: battery.approx(missions), repeats)
    t_qp, qp = median_time(lambda: battery.qp(first), repeats)
    dq = np.abs(eq14.battery_mass[:n_solver] - qp.battery_mass)
    rows.append({
        "name": "battery-approx",
        "toolkit_s": t_eq14 / n_vec,
        "baseline": "cvxpy/Clarabel QP of Eq. 13 (DPP, re-solved per instance)",
        "baseline_s": t_qp / n_solver,
        "ratio": (t_qp / n_solver) / (t_eq14 / n_vec),
        "n": n_vec,
        "note": f"max |dm_b| = {np.nanmax(dq):.2e} kg over {n_solver} instances",
    })
    return rows


if __name__ == "__main__":
    for row in run(small=True):
        print(row)
