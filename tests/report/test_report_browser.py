"""The sweep report in a real browser (Chromium driven by Playwright).

Skipped with a reason where no Chromium or Playwright is installed, except under CI=true, where
a missing browser fails the run (.ci/run installs it).
"""

import os
import shutil

import pandas as pd
import pytest

pytestmark = [pytest.mark.browser, pytest.mark.slow]


def _missing(reason):
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI=true and {reason}: .ci/run must install it")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser():
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        _missing("no Chromium on PATH (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("the Playwright package is not installed (pip install playwright)")
    with sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        try:
            yield chromium
        finally:
            chromium.close()


def _opened(browser, request, sweep_fixture, path=None):
    """The report of a sweep fixture, open in a new tab (page.errors: console errors and network requests)."""
    from optim.report import write_report

    path = write_report(request.getfixturevalue(sweep_fixture), path)  # the sweep only once a browser is there
    errors = []
    pg = browser.new_page(viewport={"width": 1300, "height": 1000})
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: errors.append(str(e)))
    # no network at view time: every request other than the file itself is refused
    pg.route("**/*", lambda route: route.continue_() if route.request.url.startswith("file:")
             else (errors.append("network: " + route.request.url), route.abort()))
    pg.goto(path.resolve().as_uri())
    pg.wait_for_selector("#cost-chart .scatterlayer .point")
    pg.errors = errors
    return pg


@pytest.fixture(scope="module")
def page(browser, request):
    pg = _opened(browser, request, "small_sweep")
    yield pg
    pg.close()


@pytest.fixture(scope="module")
def pareto(small_sweep):
    return pd.read_csv(small_sweep / "pareto.csv")


def _scenario_rows(page, pareto, front):
    distance = float(page.input_value("#sel-distance_km"))
    payload = float(page.input_value("#sel-payload_kg"))
    rows = pareto[(pareto["front"] == front) & (pareto["distance_km"] == distance) & (pareto["payload_kg"] == payload)]
    assert rows["scenario_id"].nunique() == 1
    return rows.sort_values("tjt_h", kind="stable")


def _drawn(page, chart):
    # the first trace is the front; a second one marks the paper's designs
    return page.locator(f"#{chart} .scatterlayer .trace").first.locator(".point").count()


def test_no_console_errors(page):
    assert page.errors == []


def test_points_drawn_equal_the_scenarios_rows_of_pareto_csv(page, pareto):
    assert _drawn(page, "cost-chart") == len(_scenario_rows(page, pareto, "tjt-cost")) > 0
    assert _drawn(page, "energy-chart") == len(_scenario_rows(page, pareto, "tjt-cost-energy")) > 0


def test_choosing_another_scenario_redraws_with_its_count(page, pareto):
    before = {f: len(_scenario_rows(page, pareto, f)) for f in ("tjt-cost", "tjt-cost-energy")}
    for axis in ("#sel-distance_km", "#sel-payload_kg"):
        options = page.eval_on_selector_all(f"{axis} option", "os => os.map(o => o.value)")
        page.select_option(axis, next(v for v in options if v != page.input_value(axis)))
    after = {f: len(_scenario_rows(page, pareto, f)) for f in before}
    assert after != before  # the small sweep's scenarios differ in their front sizes
    assert _drawn(page, "cost-chart") == after["tjt-cost"]
    assert _drawn(page, "energy-chart") == after["tjt-cost-energy"]
    assert page.errors == []


def test_hover_shows_the_points_drone(page, pareto):
    rows = _scenario_rows(page, pareto, "tjt-cost-energy")
    points = page.locator("#energy-chart .scatterlayer .trace").first.locator(".point")
    for i in (0, len(rows) - 1):
        box = points.nth(i).bounding_box()
        page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        label = page.locator("#energy-chart .hoverlayer .hovertext")
        label.first.wait_for()
        text = label.first.text_content()
        assert rows["drone"].iloc[i] in text
        assert rows["design_id"].iloc[i] in text
        page.mouse.move(0, 0)


def test_clicking_a_cost_point_shows_its_schedule(page, pareto):
    for axis in ("#sel-distance_km", "#sel-payload_kg"):  # 50 km, no payload: chains of 10 and 13 drones
        page.select_option(axis, page.eval_on_selector(f"{axis} option", "o => o.value"))
    rows = _scenario_rows(page, pareto, "tjt-cost")
    assert rows["hops"].max() <= 40
    points = page.locator("#cost-chart .scatterlayer .trace").first.locator(".point")
    i = len(rows) - 1
    box = points.nth(i).bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    label = page.locator("#cost-chart .hoverlayer .hovertext").first
    label.wait_for()
    assert rows["drone"].iloc[i] in label.text_content()
    page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    assert page.input_value("#gantt-design") == rows["design_id"].iloc[i]
    assert "makespan" in page.text_content("#gantt-note")
    n = int(rows["hops"].iloc[i])  # one bar row per drone of the chain
    labels = page.eval_on_selector_all("#gantt .ytick text", "ts => ts.map(t => t.textContent)")
    assert sorted(labels) == sorted(f"drone {k}" for k in range(1, n + 1))
    page.mouse.move(0, 0)
    assert page.errors == []


def _column(page, key):
    keys = page.eval_on_selector_all("#front-table thead th", "ths => ths.map(t => t.dataset.key)")
    j = keys.index(key)
    return [float(v) for v in page.eval_on_selector_all(
        f"#front-table tbody tr td:nth-child({j + 1})", "tds => tds.map(t => t.textContent)")]


def test_table_sorts(page, pareto):
    page.select_option("#table-front", "tjt-cost-energy")
    n = len(_scenario_rows(page, pareto, "tjt-cost-energy"))
    page.click("#front-table th[data-key=cost_usd]")
    up = _column(page, "cost_usd")
    assert len(up) == n and up == sorted(up) and up[0] < up[-1]
    page.click("#front-table th[data-key=cost_usd]")
    down = _column(page, "cost_usd")
    assert down == sorted(up, reverse=True)
    page.click("#front-table th[data-key=e_a2g_J]")
    energy = _column(page, "e_a2g_J")
    assert energy == sorted(energy)
    assert page.errors == []


def _hover_first_point(page, chart):
    box = page.locator(f"#{chart} .scatterlayer .trace").first.locator(".point").first.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    label = page.locator(f"#{chart} .hoverlayer .hovertext").first
    label.wait_for()
    return label


def test_catalog_markup_is_shown_as_text(browser, request, tmp_path, hostile_name):
    """A user catalog's drone name '<b>& <i>x</i> <a ...>' was read by plotly as markup in the hover text (the tags
    vanished, the label turned bold and a link appeared); the page shows it letter for letter, everywhere."""
    pg = _opened(browser, request, "hostile_sweep", tmp_path / "r.html")
    label = _hover_first_point(pg, "cost-chart")
    assert hostile_name.strip() in label.text_content()
    assert label.locator("a").count() == 0 and label.locator("tspan[style*=italic]").count() == 0
    assert hostile_name.strip() in pg.text_content("#gantt-design")
    assert hostile_name.strip() in pg.text_content("#front-table")
    assert pg.locator("#front-table a, #gantt-design a").count() == 0
    assert pg.errors == []
    pg.close()


def test_chain_kernel_page_has_no_energy_chart(browser, request, tmp_path):
    """The chain kernel computes no E_A2G: the page drew an empty 'E_A2G [J] vs TJT: 0 designs' chart."""
    pg = _opened(browser, request, "chain_sweep", tmp_path / "r.html")
    assert not pg.is_visible("#energy-chart") and pg.locator("#energy-chart .scatterlayer").count() == 0
    assert "no chart of the tjt-cost-energy front" in pg.text_content("#absent-note")
    assert pg.eval_on_selector_all("#table-front option", "os => os.map(o => o.value)") == ["tjt-cost"]
    assert _hover_first_point(pg, "cost-chart").text_content().count("E_A2G") == 0
    assert pg.errors == []
    pg.close()
