"""The sweep's figures: every scenario drawn (paged), shared axes, what is left out labelled."""

import pickle

import numpy as np
import pandas as pd
import pytest

from optim import sweep
from optim.sweep import plots

SPEC = """[grid]
distance_km = [{distances}]
payload_kg = [0, 0.2]

[model]
objective = "tjt"

[catalogs]
drone_ids = [1, 2, 3]
cell_ids = [25]
"""


@pytest.fixture
def drawn(tmp_path, monkeypatch):
    """plot_fronts on synthetic tables of 2 x 16 = 32 scenarios; each page is kept as saved, not written."""
    return _draw(tmp_path, monkeypatch, 16)


def _draw(tmp_path, monkeypatch, n_distances):
    """plot_fronts on 2 x ``n_distances`` synthetic scenarios: (spec, files, {file: figure as saved}).

    Pages of one shape are drawn on one figure in turn, so each is kept as a copy (pickled) taken when
    it is saved."""
    path = tmp_path / "spec.toml"
    path.write_text(SPEC.format(distances=", ".join(str(10 + 5 * k) for k in range(n_distances))), encoding="utf-8")
    spec = sweep.load_spec(path)
    n = spec.n_scenarios
    rows = []
    for sid in range(n):
        if sid == 5:
            continue  # a scenario without a feasible design
        for k in range(6):
            rows.append({"scenario_id": sid, "feasible": True, "tjt_h": 1.0 + k + sid, "cost_usd": 1000.0 - 50 * k,
                         "e_a2g_J": 1e3 * k, "drone": "A"})
        rows.append({"scenario_id": sid, "feasible": True, "tjt_h": 2.0 + sid, "cost_usd": np.nan, "e_a2g_J": 9e3,
                     "drone": "No Price"})
    designs = pd.DataFrame(rows)
    ok = designs[designs["cost_usd"].notna()]
    front = pd.concat([ok.assign(front=name) for name in sweep.FRONTS], ignore_index=True)
    front["distance_km"] = [spec.scenario_values()[s]["distance_km"] for s in front["scenario_id"]]
    front["design_id"] = [f"s{s}-{k}" for k, s in enumerate(front["scenario_id"])]
    front["ties"] = np.where(front["tjt_h"] == 1.0 + front["scenario_id"], 3, 1)
    saved = {}

    def keep(writer, path, figure):
        saved[path.name] = pickle.loads(pickle.dumps(figure))

    monkeypatch.setattr(plots._PageWriter, "save", keep)
    files = plots.plot_fronts(spec, front, designs, tmp_path)
    return spec, files, saved


def _panel_titles(figure):
    return [t.get_text() for ax in figure.axes if ax.get_visible() for t in ax.texts if t.get_position() == (0.5, 1.02)]


def test_every_scenario_is_drawn_on_pages(drawn):
    spec, files, saved = drawn
    assert plots.PANELS_PER_PAGE < spec.n_scenarios <= 2 * plots.PANELS_PER_PAGE
    assert files == ["fronts_cost_tjt.png", "fronts_cost_tjt-p2.png", "fronts_energy_tjt.png",
                     "fronts_energy_tjt-p2.png", "fronts_cost_distance.png"]
    values = spec.scenario_values()
    for base in ("fronts_cost_tjt", "fronts_energy_tjt"):
        titles = _panel_titles(saved[f"{base}.png"]) + _panel_titles(saved[f"{base}-p2.png"])
        assert titles == [plots._title(v) for v in values]  # each scenario once, in order
        assert "page 2 of 2" in saved[f"{base}-p2.png"]._suptitle.get_text()


def test_panels_share_their_axes_across_pages(drawn):
    _, _, saved = drawn
    for base in ("fronts_cost_tjt", "fronts_energy_tjt"):
        limits = {(ax.get_xlim(), ax.get_ylim()) for name in (f"{base}.png", f"{base}-p2.png")
                  for ax in saved[name].axes if ax.get_visible()}
        assert len(limits) == 1


def test_exclusions_and_ties_are_labelled(drawn):
    _, _, saved = drawn
    energy = saved["fronts_energy_tjt.png"]
    legend = [t.get_text() for t in energy.legends[0].get_texts()]
    assert "drone without a price: not on the front" in legend
    notes = " ".join(t.get_text() for t in energy.texts)
    assert "31 feasible designs of drones without a price (No Price)" in notes and "infeasible" in notes
    cost = saved["fronts_cost_tjt.png"]
    assert "drone without a price: not on the front" not in [t.get_text() for t in cost.legends[0].get_texts()]
    labels = [t.get_text() for ax in cost.axes for t in ax.texts]
    assert labels.count("x3") == plots.PANELS_PER_PAGE - 1  # one tied point per panel, scenario 5 has none
    assert "no feasible design" in labels
    top = max(ax.get_position().y1 for ax in cost.axes if ax.get_visible())
    assert top < cost._suptitle.get_position()[1]  # the title sits above the top row


def test_cost_distance_summary_has_every_front_point(drawn):
    spec, _, saved = drawn
    fig = saved["fronts_cost_distance.png"]
    ax = fig.axes[0]
    points = ax.collections[0].get_offsets()
    assert len(points) == (spec.n_scenarios - 1) * 6
    lines = [line for line in ax.get_lines() if line.get_label().startswith("cheapest front design")]
    assert [line.get_label() for line in lines] == ["cheapest front design: payload 0 kg",
                                                    "cheapest front design: payload 0.2 kg"]
    for line in lines:
        assert np.allclose(line.get_ydata(), 750.0)  # the cheapest of each scenario's six


def _tick_labels(ax, ha):
    """(value written, position along the axis) of the numeric labels of ``ax`` aligned ``ha``."""
    out = []
    for t in ax.texts:
        try:
            value = float(t.get_text())
        except ValueError:
            continue  # titles, tie counts, "no feasible design"
        if t.get_ha() == ha:
            x, y = t.get_position()
            out.append((value, x if ha == "center" else y))
    return out


@pytest.mark.parametrize("n_distances", [16, 20])
def test_outer_panels_carry_the_tick_labels(tmp_path, monkeypatch, n_distances):
    """Left column: y labels; the lowest panel of each column: x labels; inner panels none. Each label
    sits at the value it writes, inside the shared limits, two or more per labelled axis. With 40
    scenarios page 2 has 10 panels: the last two columns end on its first row."""
    spec, files, saved = _draw(tmp_path, monkeypatch, n_distances)
    pages = [name for name in files if name != "fronts_cost_distance.png"]
    assert sum(len([ax for ax in saved[name].axes if ax.get_visible()]) for name in pages) == 2 * spec.n_scenarios
    for name in pages:
        figure = saved[name]
        visible = [ax for ax in figure.axes if ax.get_visible()]
        cols = len({round(ax.get_position().x0, 6) for ax in figure.axes})
        for k, ax in enumerate(visible):
            left, lowest = k % cols == 0, k + cols >= len(visible)
            for ha, labelled, lim in (("right", left, ax.get_ylim()), ("center", lowest, ax.get_xlim())):
                labels = _tick_labels(ax, ha)
                if not labelled:
                    assert labels == [], (name, k, ha)
                    continue
                assert len(labels) >= 2, (name, k, ha, labels)
                for value, at in labels:
                    assert value == pytest.approx(at, rel=1e-12) and min(lim) <= at <= max(lim), (name, k, value, at)
    if n_distances == 20:
        lowest = [k for k, ax in enumerate(a for a in saved["fronts_cost_tjt-p2.png"].axes if a.get_visible())
                  if _tick_labels(ax, "center")]
        assert lowest == [4, 5, 6, 7, 8, 9]
