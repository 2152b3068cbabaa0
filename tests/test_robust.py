

def test_cli_design_robust_table(cli):
    status, out, err = cli("design", "--distance", "40", "--payload", "0.15", "--max-hops", "12", "--sun", "weather",
                           "--weather", "sand-point", "--start-window", "2025-09-01:2025-09-02", "--start-step",
                           "daily", "--quantile", "0.8", "--top", "3")
    assert status == 0, err
    header, columns = out.splitlines()[:2]
    assert "TMY: dates matched by month, day, hour" in header and "P80 over 2 starts" in header
    for col in ("tjt_h", "tjt_p50_h", "tjt_p80_h", "tjt_worst_h", "starts"):
        assert col in columns.split()


def test_api_keywords_match_the_scenario():
    import optim

    res = optim.run_design(distance_km=40, payload_kg=0.15, max_hops=12, sun="weather", weather="sand-point",
                           start_window="2025-09-01:2025-09-01", start_step="hourly", quantile=0.5, tilt_deg=30.0,
                           azimuth_deg=180.0, top=3)
    sc = res.scenario
    assert (sc.weather, sc.start_window, sc.quantile, sc.tilt, sc.azimuth) == ("sand-point", ("2025-09-01",
                                                                                              "2025-09-01"), 0.5,
                                                                               30.0, 180.0)
    assert (res.best["starts"] == 24).all() and "tjt_p50_h" in res.best.columns
