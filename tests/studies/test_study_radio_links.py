"""The radio-links study: Table 3 with the radio bound, for landed and hovering relays."""

import importlib.util
import math

import numpy as np
import pandas as pd
import pytest


def _load(root):
    spec = importlib.util.spec_from_file_location("radio_links", root / "studies" / "radio_links.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_study_writes_its_outputs_only_in_its_folder(root, tmp_path):
    from optim.model import radio as radiolink

    out = _load(root).main(out=tmp_path / "rl", small=True)
    names = {p.name for p in out.iterdir()}
    assert names == {"ranking.csv", "link_ranges.csv", "tjt_flight_vs_radio.png", "findings.md"}
    assert list(tmp_path.iterdir()) == [tmp_path / "rl"]
    assert (out / "tjt_flight_vs_radio.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    t = pd.read_csv(out / "ranking.csv")
    assert len(t) == 39
    # flight-only column is Table 3 (rule paper): Mantis Q first at 13.99 h
    assert t.iloc[0]["drone"] == "Yuneec Mantis Q" and round(t.iloc[0]["tjt_h_flight"], 2) == 13.99
    assert set(t["hop_limit_flight"]) == {"flight"}
    d_ground = float(radiolink.radio_range_for("default", "ground", 0.3))
    d_hover = float(radiolink.radio_range_for("default", "hover", 0.3, 100.0))
    for case, d in (("ground", d_ground), ("hover", d_hover)):
        radio_rows = t[t[f"hop_limit_{case}"] == "radio"]
        assert len(radio_rows) >= 38
        assert np.all(radio_rows[f"hops_{case}"] == math.floor(100e3 / d) + 1)  # rule paper, non-integer D/s
        np.testing.assert_allclose(radio_rows[f"hop_km_{case}"], d / 1e3, rtol=1e-5)
        assert np.all(t[f"tjt_h_{case}"] >= t["tjt_h_flight"] - 1e-9)
    # landed relays are worse than hovering ones, which are worse than flight-only
    assert np.all(t["tjt_h_ground"] > t["tjt_h_hover"])
    assert t.sort_values("rank_ground").iloc[0]["drone"] != "Yuneec Mantis Q"

    ranges = pd.read_csv(out / "link_ranges.csv")
    fs = ranges[(ranges["radio"] == "xbee-pro-900hp") & (ranges["model"] == "free-space")].iloc[0]
    assert bool(fs["horizon_limited"]) and fs["radio_range_km"] == pytest.approx(4.515, abs=1e-3)
    tr = ranges[(ranges["radio"] == "xbee-pro-900hp") & (ranges["model"] == "two-ray")].iloc[0]
    assert tr["snr_at_range_dB"] == pytest.approx(10.0, abs=1e-6)

    text = (out / "findings.md").read_text(encoding="utf-8")
    assert "## Radio links" in text
    assert "3.91 km on the geometric earth, 4.52 km on the 4/3 earth" in text
    assert f"{d_ground:.0f} m per hop" in text


def test_optim_study_runs_it_by_name(cli, tmp_path):
    status, out, err = cli("study", "radio-links", "--out", tmp_path / "x", "--small")
    assert status == 0 and "radio-links: wrote" in out
    assert (tmp_path / "x" / "findings.md").is_file()
