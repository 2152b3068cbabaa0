"""The command line names its flag where the library names its parameter: ``optim CMD: error: FLAG: reason``."""

import pytest


@pytest.mark.parametrize("argv, line", [
    (["battery", "--speed", "0"], "optim battery: error: --speed: got 0, allowed: > 0"),
    (["battery", "--max-battery-mass", "-1"], "optim battery: error: --max-battery-mass: got -1, allowed: > 0"),
    (["rank", "--fade-margin-db", "3"],
     "optim rank: error: --fade-margin-db: applies to the link budget: add --radio MODULE|default"),
    (["rank", "--relay", "ground", "--hover-height", "50"], "optim rank: error: --hover-height: applies to the link"),
    (["design", "--site", "52,21"], "optim design: error: --site: only with --sun clear-sky"),
    (["design", "--sun", "clear-sky", "--site", "52,21"],
     "optim design: error: --start: --sun clear-sky needs --site LAT,LON[,ALT] and --start ISO-DATETIME"),
    (["design", "--radio", "default", "--radio-range-km", "5"],
     "optim design: error: --radio-range-km: and --radio: give one of them"),
    # rank took the smaller of the two and its Assumed line named only the link budget's range
    (["rank", "--radio", "default", "--radio-range-km", "5"],
     "optim rank: error: --radio-range-km: and --radio: give one of them"),
    (["simulate", "--drone", "3", "--cell", "25", "--distance", "5", "--airborne", "0"],
     "optim simulate: error: --airborne 0: allowed: an integer >= 1"),
    # the battery solve halves the range a fixed number of times: 1e200 x stock gave a 2.9e174 kg battery
    # ... and the value is echoed as typed (it was the Python tuple "(1.0, 1e+200)")
    (["design", "--resize-battery", "1:1e200"], "optim design: error: --resize-battery 1:1e200: allowed"),
    # 1e300 km listed every design with -2^63 drones and the reason "hop too long"
    (["design", "--distance", "1e300"], "optim design: error: --distance: got 1e+300; allowed: at most 1e+12 m "
                                        "(1e+09 km)"),
    (["design", "--resize-battery", "0.25:2e6"], "optim design: error: --resize-battery 0.25:2e6: allowed"),
    # the hop counts of a 1e300 cm2 panel wrapped in int64: a numpy ValueError traceback
    # ... and the guard named --max-hops, which was not given: the top of the panel range bounds the hop count
    (["design", "--panel-area-range", "1:1e300"],
     "optim design: error: --panel-area-range 1:1e300: 2.27e+300 designs to evaluate"),
    (["design", "--panel-area-range", "1:1e8"], "optim design: error: --panel-area-range 1:1e8: 226883500 designs"),
    (["design", "--max-hops", "100000000"], "optim design: error: --max-hops: 2"),
    # a year of hourly starts ran for minutes and took gigabytes: refused before any journey
    (["design", "--sun", "clear-sky", "--site", "45,10", "--start-window", "2025-01-01:2025-12-31", "--distance", "40",
      "--payload", "0.15", "--max-hops", "30"],
     "optim design: error: --start-window 2025-01-01:2025-12-31: 8760 hourly starts x 3579 designs = 3.14e+07 "
     "design-starts, more than the limit 2e+07; give --start-step daily or a shorter window\n"),
])
def test_parameter_errors_are_reported_under_the_flag(cli, argv, line):
    status, out, err = cli(*argv)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith(line), err


def test_the_design_count_guard_names_every_option_that_bounds_it(cli):
    status, out, err = cli("design", "--panel-area-range", "1:1e8")
    assert status == 2 and out == "" and err.count("\n") == 1
    for flag in ("--panel-area-range", "--max-panel-area", "--max-tjt", "--budget", "--max-hops"):
        assert flag in err, err
    assert "max_" not in err and "_cm2" not in err, err


def test_query_refuses_several_statements(cli, small_sweep):
    """'select 1 as a; select count(*) from designs' showed the last result only, silently."""
    status, out, err = cli("query", small_sweep, "select 1 as a; select count(*) from designs")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("optim query: error: SQL: 2 statements; allowed: one"), err
    status, out, err = cli("query", small_sweep, "select 1 as a;")
    assert status == 0 and err == "", err


@pytest.mark.parametrize("argv, flag", [
    # 1e308 overflowed: cost_usd = inf printed with exit status 0
    (["design", "--battery-cost", "1e308"], "--battery-cost"),
    (["design", "--charging-cost", "1e308"], "--charging-cost"),
    (["design", "--panel-price", "1e308"], "--panel-price"),
    (["select", "--charging-cost", "1e308"], "--charging-cost"),
    (["rank", "--charging-cost", "2e12"], "--charging-cost"),
])
def test_a_price_beyond_any_chain_is_refused_with_its_range(cli, argv, flag):
    status, out, err = cli(*argv)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f"optim {argv[0]}: error: {flag}: got ") and "<= 1e+12" in err, err


def test_prices_up_to_the_cap_are_finite_and_the_help_states_the_cap(cli):
    from optim.cli import build_parser
    from optim.model.chain import MAX_PRICE_USD

    status, out, err = cli("select", "--charging-cost", "1e12", "--budget", "1e308", "--format", "json")
    assert status == 0 and err == "" and "Infinity" not in out
    sub = next(a for a in build_parser()._actions if a.dest == "command").choices
    for command, flags in (("design", ("--charging-cost", "--battery-cost", "--panel-price")),
                           ("rank", ("--charging-cost",)), ("select", ("--charging-cost",))):
        for action in sub[command]._actions:
            if action.option_strings[-1:] and action.option_strings[-1] in flags:
                assert f"at most {MAX_PRICE_USD:g}:" in action.help, (command, action.help)


def test_an_uncountable_chain_has_no_cost(cli):
    """1e300 km at a 1e12 USD charging system gave cost_usd = inf and an overflow RuntimeWarning; such a chain is
    now refused (test_rank_and_select_refuse_a_chain_longer_than_the_search_takes), and the longest one over a
    1e-8 km radio hop needs 1e20 drones, past the integers a float counts exactly: no count, so no cost."""
    import io

    import pandas as pd

    status, out, err = cli("rank", "--distance", "1e9", "--radio-range-km", "1e-8", "--charging-cost", "1e12",
                           "--format", "csv")
    assert status == 0 and err == "", err
    frame = pd.read_csv(io.StringIO(out))
    assert frame["hops"].isna().all() and frame["cost_usd"].isna().all()


@pytest.mark.parametrize("command", ["rank", "select"])
def test_rank_and_select_refuse_a_chain_longer_than_the_search_takes(cli, command):
    """rank and select took 1e300 km (design refused it): every drone ranked 'ok' with no hop count and no cost."""
    status, out, err = cli(command, "--distance", "1e300")
    assert (status, out) == (2, "")
    assert err == f"optim {command}: error: --distance: got 1e+300; allowed: at most 1e+12 m (1e+09 km)\n"
    status, out, err = cli(command, "--distance", "1e9", "--format", "csv")  # the cap itself is a chain
    assert status == 0 and err == "" and out


@pytest.mark.parametrize("argv, line", [
    (["design", "--distanc", "40"], "optim design: error: unrecognized arguments: --distanc 40 (--distanc: did you mean "
                                    "--distance?) (see 'optim design --help')\n"),
    (["rank", "--dist=40"], "optim rank: error: unrecognized arguments: --dist=40 (--dist: did you mean --distance?) "
                            "(see 'optim rank --help')\n"),
    (["catalog", "validate", "catalogs/drones.csv", "--kin", "drones"],
     "optim catalog validate: error: unrecognized arguments: --kin drones (--kin: did you mean --kind?) (see 'optim "
     "catalog validate --help')\n"),
    (["--versio"], "optim: error: unrecognized arguments: --versio (see 'optim --help')\n"),
])
def test_a_shortened_option_is_refused_in_one_line(cli, root, monkeypatch, argv, line):
    """Before: argparse took ``--distanc 40`` for ``--distance 40`` (and ``--versio`` for ``--version``), so a
    command line that works today would break, or change meaning, when an option of that start is added."""
    monkeypatch.chdir(root)
    status, out, err = cli(*argv)
    assert (status, out, err) == (2, "", line)


def test_every_parser_refuses_abbreviations():
    """The top level and every sub-command (and sub-sub-command) parser: ``allow_abbrev`` is off."""
    import argparse

    from optim.cli import build_parser

    seen, todo = [], [build_parser()]
    while todo:
        parser = todo.pop()
        seen.append(parser)
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                todo.extend(action.choices.values())
    assert len(seen) > 10 and all(p.allow_abbrev is False for p in seen), [p.prog for p in seen if p.allow_abbrev]
