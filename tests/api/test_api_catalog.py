"""The API of the catalogs and of the start instant: ``catalog_paths``, ``catalog_table``,
``validate_catalog``, ``load_drones(add=)`` and ``resolve_start`` give what ``optim catalog``,
``--add-drones`` and ``--start sunrise`` give, checked against the files themselves and pvlib."""

import csv
import json
import math
from pathlib import Path

import pandas as pd
import pytest

import optim
from optim.errors import InputError


def _json_rows(frame):
    """A frame's rows as the CLI's JSON reads back: NaN as None [-]."""
    return [{k: None if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()}
            for row in frame.to_dict(orient="records")]


def _data_rows(path):
    """The rows of a catalog file after its ``#`` lines and header, read with the csv module [-]."""
    lines = [line for line in Path(path).read_text(encoding="utf-8-sig").splitlines()
             if line.strip() and not line.startswith("#")]
    return list(csv.reader(lines))


#: The bundled drone the added one copies [-].
TWIN_OF = "Yuneec Mantis Q"


@pytest.fixture
def added_drone(tmp_path):
    """A drone file to add: the bundled Yuneec Mantis Q under a new id and name, no metadata lines."""
    header, *rows = _data_rows(optim.catalog_paths("drones")["path"].iloc[0])
    first = next(r for r in rows if r[1] == TWIN_OF)
    first[0], first[1] = "901", "Twin Test Drone"
    path = tmp_path / "mine.csv"
    with open(path, "w", newline="", encoding="utf-8") as handle:
        csv.writer(handle, lineterminator="\n").writerows([header, first])
    return path


def test_catalog_paths_are_the_cli_s_and_the_loaders(cli):
    paths = optim.catalog_paths()
    status, out, _ = cli("catalog", "path", "--format", "json")
    assert status == 0 and _json_rows(paths) == json.loads(out)
    assert paths["kind"].tolist() == ["drones", "cells"]
    assert paths["path"].tolist() == [optim.load_drones().attrs["catalog"]["path"],
                                      optim.load_cells().attrs["catalog"]["path"]]
    status, out, _ = cli("catalog", "path", "cells")
    assert out == optim.catalog_paths("cells")["path"].iloc[0] + "\n"


@pytest.mark.parametrize("kind", ["drones", "cells"])
def test_catalog_table_is_the_file_as_the_cli_shows_it(cli, kind):
    table = optim.catalog_table(kind)
    status, out, _ = cli("catalog", "show", kind, "--format", "json")
    assert status == 0 and _json_rows(table) == json.loads(out)
    header, *rows = _data_rows(optim.catalog_paths(kind)["path"].iloc[0])
    assert list(table.columns) == header and len(table) == len(rows) == len(optim.catalog_table(kind, None))
    first = table.iloc[0]
    assert [("" if pd.isna(v) else v) for v in first] == [type(v)(c) if c and not isinstance(v, str) else c
                                                         for v, c in zip(first, rows[0])]


def test_validate_catalog_gives_the_cli_s_row(cli, added_drone):
    bundled = optim.catalog_paths("cells")["path"].iloc[0]
    row = optim.validate_catalog(bundled)
    status, out, _ = cli("catalog", "validate", bundled, "--format", "json")
    assert status == 0 and _json_rows(row) == json.loads(out)
    assert list(row.columns) == ["file", "kind", "valid", "rows", "version"]
    assert row.iloc[0]["rows"] == len(_data_rows(bundled)) - 1 and row.iloc[0]["kind"] == "cells"
    added = optim.validate_catalog(added_drone, added=True)
    status, out, _ = cli("catalog", "validate", added_drone, "--added", "--format", "json")
    assert status == 0 and _json_rows(added) == json.loads(out)
    assert list(added.columns) == ["file", "kind", "valid", "new_rows", "merged_rows"]
    assert (added.iloc[0]["new_rows"], added.iloc[0]["merged_rows"]) == (1, len(optim.load_drones()) + 1)


@pytest.mark.parametrize("call, parameter, message", [
    (lambda p: optim.catalog_paths("planes"), "kind", "kind 'planes': allowed: drones|cells"),
    (lambda p: optim.catalog_table("planes"), "kind", "kind 'planes': allowed: drones|cells"),
    (lambda p: optim.catalog_table("drones", 5), "path", "path: got int; allowed: a catalog CSV path or None (bundled)"),
    (lambda p: optim.validate_catalog(None), "path", "path: got NoneType; allowed: a catalog CSV path"),
    (lambda p: optim.validate_catalog(p, "planes"), "kind", "kind 'planes': allowed: drones|cells"),
    (lambda p: optim.validate_catalog(p, added="yes"), "added", "added: got str; allowed: True or False"),
    (lambda p: optim.load_drones(add=7), "add", "add: got int; allowed: a catalog CSV path (rows to add) or None"),
])
def test_catalog_keywords_name_themselves(added_drone, call, parameter, message):
    with pytest.raises(InputError) as info:
        call(added_drone)
    assert info.value.parameter == parameter and str(info.value) == message


@pytest.mark.parametrize("text, what", [("", "empty file"), ("\n  \n", "empty file"),
                                        ("# version: 1\n", "no header row")])
def test_an_empty_catalog_file_says_it_is_empty(cli, tmp_path, text, what):
    """Before: a zero-byte file was ``--kind: ...: cannot tell drones from cells ...; give --kind``,
    though no --kind makes it valid."""
    (tmp_path / "c.csv").write_text(text)
    status, out, err = cli("catalog", "validate", tmp_path / "c.csv")
    assert (status, out) == (2, "")
    assert err == (f"optim catalog: error: {tmp_path / 'c.csv'}: {what}; expected a drones or cells catalog CSV "
                   "(a header starting with drone_id or cell_id)\n")


def test_a_file_of_no_kind_blames_kind(cli, tmp_path):
    (tmp_path / "xy.csv").write_text("x,y\n1,2\n")
    with pytest.raises(InputError) as info:
        optim.validate_catalog(tmp_path / "xy.csv")
    assert info.value.parameter == "kind" and str(info.value).endswith("give kind drones|cells")
    status, _, err = cli("catalog", "validate", tmp_path / "xy.csv")
    assert status == 2 and err.startswith("optim catalog: error: --kind: ") and "give --kind drones|cells" in err
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(InputError) as info:
        optim.validate_catalog(tmp_path / "empty.csv")
    assert info.value.parameter is None and "empty file" in str(info.value)


def test_load_drones_add_is_the_cli_s_add_drones(cli, added_drone):
    merged = optim.load_drones(add=added_drone)
    bundled = optim.load_drones()
    assert len(merged) == len(bundled) + 1 and merged["model"].iloc[-1] == "Twin Test Drone"
    pd.testing.assert_frame_equal(merged.iloc[:-1], bundled)
    # the added drone is its twin in SI, but for its id and name
    twin, source = merged.iloc[-1], bundled[bundled["model"] == TWIN_OF].iloc[0]
    pd.testing.assert_series_equal(twin.drop(["drone_id", "model"]), source.drop(["drone_id", "model"]),
                                   check_names=False)
    status, out, _ = cli("rank", "--distance", 40, "--add-drones", added_drone, "--format", "json")
    api = optim.rank_drones(distance_km=40, drones=merged)
    rows = json.loads(out)
    assert status == 0 and _json_rows(api) == [{k: r[k] for k in api.columns} for r in rows]
    assert rows[0]["assumed_drones_catalog"].endswith(f" + {added_drone}")
    tjt = api.set_index("drone")["tjt_h"]
    assert tjt["Twin Test Drone"] == tjt[TWIN_OF] and not math.isnan(tjt[TWIN_OF])
    assert len(optim.load_cells(add=None)) == len(optim.load_cells())


SITE = "-33.9,18.4"


@pytest.mark.parametrize("event, elevation_deg", [("sunrise", -50 / 60), ("dawn", -6.0)])
def test_resolve_start_is_the_cli_s_start_and_the_sun_is_there(cli, event, elevation_deg):
    """The instant ``--start EVENT:DATE`` resolves to, and the sun's elevation there (pvlib, independent of the
    one-minute grid the event is searched on)."""
    import pvlib

    start = optim.resolve_start(f"{event}:2025-06-21", site=SITE)
    status, out, _ = cli("design", "--distance", 30, "--sun", "clear-sky", "--site", SITE, "--start",
                         f"{event}:2025-06-21", "--top", 1, "--format", "json")
    assert status == 0 and json.loads(out)[0]["assumed_start"] == start
    when = pd.DatetimeIndex([pd.Timestamp(start)])
    elevation = pvlib.solarposition.get_solarposition(when, -33.9, 18.4, 0)["elevation"].iloc[0]
    assert abs(elevation - elevation_deg) < 0.05  # the sun moves ~0.2 deg a minute at this latitude in June
    assert start.startswith("2025-06-21T0") and start.endswith("+00:00")


@pytest.mark.parametrize("start, site, parameter, message", [
    ("sunrise:2025-06-21", None, "start", "start: 'sunrise:2025-06-21' needs site LAT,LON[,ALT]"),
    ("2025-06-21T06:00", None, "start", "start: '2025-06-21T06:00' has no time zone; add one (e.g. 2025-06-21T06:00Z "
                                        "for UTC, 2025-06-21T06:00+03:00) or use sunrise[:DATE] / dawn[:DATE]"),
    ("sunrise:2025-13-40", SITE, "start", "start: 'sunrise:2025-13-40': allowed: sunrise:YYYY-MM-DD"),
    ("sunrise", "91,0", "site", "site: '91,0': site latitude 91.0: allowed: a number in [-90, 90]"),
])
def test_resolve_start_names_the_keyword_at_fault(start, site, parameter, message):
    with pytest.raises(InputError) as info:
        optim.resolve_start(start, site=site)
    assert info.value.parameter == parameter and str(info.value) == message


def test_resolve_start_keeps_a_zoned_instant_and_none():
    assert optim.resolve_start("2025-06-21T06:00+03:00", site=SITE) == "2025-06-21T06:00+03:00"
    assert optim.resolve_start(None) is None
