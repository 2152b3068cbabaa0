"""Progress of a real-sun design search (optim.design.progress): counts, stages, and no effect on the result.

References: the counts are checked against the designs x starts of the result itself (every design's
journeys from every start are evaluated once at its battery), and :func:`bisect_steps` against the
halvings :func:`optim.design.node_energy.bisect` takes, counted by its calls.
"""

import numpy as np
import pandas as pd
import pytest

from optim import catalog
from optim.design import node_energy, robust, search
from optim.design.progress import DesignProgress, Meter, stage

DAY = ("2025-09-01", "2025-09-01")  # 24 hourly starts
BASE = dict(sun="clear-sky", site=(45.0, 10.0), start_window=DAY, distance=40e3, payload=0.15, objective="tjt")
#: the energy objective lowers late batteries to meet max_tjt by a bisection (the "max-tjt battery" stage)
LATE = dict(BASE, max_hops=12, objective="energy", max_tjt=100 * 3600.0, resize=(0.5, 2.0))


@pytest.fixture(scope="module")
def catalogs():
    return catalog.load_drones(), catalog.load_cells()


def _check_counts(seen):
    """Monotone design-starts, never above the total, one final snapshot (the last) at the total."""
    done = [s.done for s in seen]
    assert done == sorted(done) and all(s.done <= s.total for s in seen)
    assert seen[-1].final and not any(s.final for s in seen[:-1])
    assert seen[-1].done == seen[-1].total == seen[-2].total  # the last block ends what was planned


@pytest.mark.parametrize("extra", [dict(max_hops=12), {}, LATE], ids=["bounded", "hop-bound", "max-tjt"])
def test_counts_are_monotone_and_end_at_the_total_in_small_blocks(catalogs, monkeypatch, extra):
    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 24 * 37)  # 37 designs a block
    seen = []
    res = search.evaluate(*catalogs, search.Scenario(**{**BASE, **extra}), progress=seen.append)
    _check_counts(seen)
    totals = [s.total for s in seen]
    assert totals == sorted(totals)  # the bisection is planned with the steps it takes: no correction
    stages = {s.stage for s in seen}
    if "max_tjt" in extra:
        assert stages == {"journeys", "max-tjt battery"}
        assert seen[-1].done > 24 * len(res.designs)  # the bisection re-evaluates the late designs
    elif "max_hops" in extra:
        assert stages == {"journeys"} and len(seen) > 20
        assert seen[-1].done == 24 * len(res.designs)  # every design once, from all 24 starts
    else:  # no limit on the hop count: the hop bound's journeys come first
        assert [s.stage for s in seen][0] == "hop bound" and stages == {"hop bound", "journeys"}
        assert seen[-1].done > 24 * len(res.designs)


@pytest.mark.parametrize("extra", [dict(max_hops=12), LATE], ids=["bounded", "max-tjt"])
def test_the_designs_are_bit_identical_with_and_without_progress(catalogs, monkeypatch, extra):
    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 24 * 101)
    sc = search.Scenario(**{**BASE, **extra})
    silent = search.evaluate(*catalogs, sc)
    seen = []
    reported = search.evaluate(*catalogs, sc, progress=seen.append)
    assert len(seen) > 3
    pd.testing.assert_frame_equal(reported.designs, silent.designs, check_exact=True)
    pd.testing.assert_frame_equal(reported.best, silent.best, check_exact=True)


def test_a_constant_sun_counts_nothing(catalogs):
    seen = []
    search.evaluate(*catalogs, search.Scenario(distance=40e3, max_hops=12), progress=seen.append)
    assert [(p.done, p.total, p.stage, p.final) for p in seen] == [(0, 0, "journeys", True)]


def test_a_shared_meter_is_left_open_and_the_stage_restored():
    meter = Meter(progress=None)
    with stage(meter, "max-tjt battery", planned=100):
        meter.plan(60)
        meter.step(60)
        assert (meter.stage, meter.total, meter.budget) == ("max-tjt battery", 100, 40)
    assert (meter.stage, meter.total, meter.budget) == ("journeys", 60, 0)  # what it left is taken off
    with stage(None, "hop bound"):  # no meter: nothing to count
        pass


@pytest.mark.parametrize("top", [1.0, 5.0])
def test_bisect_steps_is_the_halvings_bisect_takes(top):
    """Exact for brackets within [0, 1] (an absolute tolerance); above, at most log2(top) short."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        lo = rng.uniform(0.0, top / 2, 50)
        hi = np.minimum(lo + rng.uniform(1e-9, top / 2, 50), top)
        root = rng.uniform(lo, hi)
        calls = []

        def fun(m):
            calls.append(1)
            return root - m
        node_energy.bisect(fun, lo, hi, 60)
        short = len(calls) - node_energy.bisect_steps(lo, hi, 60)
        assert short == 0 if top == 1.0 else 0 <= short <= np.log2(top)
    assert node_energy.bisect_steps(np.zeros(3), np.ones(3), 20) == 20  # capped at the most halvings


def test_describe_names_counts_rate_and_time_left():
    p = DesignProgress(done=400_000, total=1_000_000, elapsed_s=2.0, stage="journeys")
    assert p.design_starts_per_s == 200_000 and p.time_left_s == 3.0
    assert p.describe() == "design: 400,000/1,000,000 design-starts (journeys), 200,000 design-starts/s, 3 s left"
    assert DesignProgress(0, 10, 0.5).describe() == "design: 0/10 design-starts (journeys)"  # no rate yet
    final = DesignProgress(1_000_000, 1_000_000, 5.0, final=True)
    assert final.describe() == "design: 1,000,000 design-starts in 5.0 s, 200,000 design-starts/s"
    recent = DesignProgress(400_000, 1_000_000, 2.0, recent_per_s=100_000.0)  # the work slowed down
    assert recent.time_left_s == 6.0
    assert recent.describe() == "design: 400,000/1,000,000 design-starts (journeys), 100,000 design-starts/s, 6 s left"


def test_the_recent_rate_looks_back_its_window_and_no_further():
    from optim.progress import RecentRate

    recent = RecentRate(window_s=6.0, start=0.0)
    assert recent.add(2.0, 2_000) == 1_000  # fast at first ...
    assert recent.add(4.0, 4_000) == 1_000
    assert recent.add(8.0, 4_400) == (4_400 - 2_000) / 6.0  # from the mark 6 s back, not the start
    assert recent.add(12.0, 4_800) == (4_800 - 4_000) / 8.0  # ... slow now: the fast marks are gone
