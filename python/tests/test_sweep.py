"""sweep, compare and tune from Python against the CLI's tables."""

import csv
import json

import numpy as np
import pytest

import hydroservo as hs
from conftest import run_cli


def test_sweep_equals_the_clis_table(cli, examples, tmp_path):
    scenario = examples / "paper_mcu.toml"
    # max_steps = 300 stops each run short of its ~500 steps (too_much_work): the stop column too.
    run_cli(cli, "sweep", scenario, "--vary", "plant.mass_kg=5,9.19,20", "--vary",
            "solver.max_steps=300,100000", "--out", tmp_path, "--jobs", "2", check=False)
    with open(tmp_path / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    got = hs.sweep(hs.Scenario.load(scenario),
                   vary={"plant.mass_kg": [5, 9.19, 20], "solver.max_steps": [300, 100000]}, jobs=2)
    assert len(got["run"]) == len(rows) == 6
    assert "too_much_work" in got["stop"] and "" in got["stop"], got["stop"]
    for column, values in got.items():
        if column in ("solver", "verdict", "press_verdict", "stop", "error"):
            assert values == [r[column] for r in rows]
            continue
        want = np.array([float(r[column]) if r[column] != "" else np.nan for r in rows])
        np.testing.assert_array_equal(values.astype(float), want, err_msg=column)


def test_monte_carlo_is_deterministic_in_the_seed_not_the_jobs():
    s = hs.Scenario()
    a = hs.sweep(s, monte_carlo=4, spread={"plant.mass_kg": 0.1}, seed=3, jobs=1)
    b = hs.sweep(s, monte_carlo=4, spread={"plant.mass_kg": 0.1}, seed=3, jobs=2)
    np.testing.assert_array_equal(a["plant.mass_kg"], b["plant.mass_kg"])
    np.testing.assert_array_equal(a["final_position_m"], b["final_position_m"])


def test_spread_shapes_and_corners_draw_as_the_cli_does(cli, tmp_path):
    shaped = {"plant.bulk_modulus_pa": (0.3, "lognormal"), "plant.mass_kg": (0.1, "uniform")}
    shaped_flags = ["--spread", "plant.bulk_modulus_pa=0.3:lognormal", "--spread",
                    "plant.mass_kg=0.1:uniform"]
    plain = {"plant.bulk_modulus_pa": 0.3, "plant.mass_kg": 0.1}  # corners take no shape
    plain_flags = ["--spread", "plant.bulk_modulus_pa=0.3", "--spread", "plant.mass_kg=0.1"]
    for spreads, flags, extra, kwargs in (
            (shaped, shaped_flags, ["--monte-carlo", "20", "--seed", "5"],
             {"monte_carlo": 20, "seed": 5}),
            (plain, plain_flags, ["--corners"], {"corners": True})):
        out = tmp_path / ("corners" if "corners" in kwargs else "draws")
        run_cli(cli, "sweep", *flags, *extra, "--plot", "none", "--out", out)
        with open(out / "sweep.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        got = hs.sweep(hs.Scenario(), spread=spreads, **kwargs)
        for key in spreads:
            np.testing.assert_array_equal(got[key], [float(r[key]) for r in rows], err_msg=key)
    assert len(got["run"]) == 4
    assert sorted(set(got["plant.mass_kg"])) == pytest.approx([9.19 * 0.9, 9.19 * 1.1])


def test_sweep_refuses_bad_keys_before_running():
    with pytest.raises(ValueError, match="mass_kg"):
        hs.sweep(hs.Scenario(), vary={"plant.mass_kg": [-1.0]})
    with pytest.raises(ValueError, match="finite"):
        hs.sweep(hs.Scenario(), vary={"plant.mass_kg": [np.nan]})


def test_compare_takes_one_name_as_a_string():
    # Issue 25.13: "pd" was iterated as "p", "d" ("p" is unknown).
    s = hs.Scenario()
    one = hs.compare(s, "pd")
    assert [r["controller"] for r in one] == ["pd"]
    assert str(one) == str(hs.compare(s, ["pd"]))  # str: NaN cells compare equal


def test_tune_equals_the_clis_json_and_is_checked_by_simulation(cli, examples):
    scenario = examples / "paper_mcu.toml"
    want = json.loads(run_cli(cli, "tune", scenario, "--json", "--quiet").stdout)
    got = hs.tune(hs.Scenario.load(scenario))
    for key in ("kp_v_per_m", "kd_v_s_per_m", "feasible", "simulation_check"):
        assert got[key] == want[key], key
    assert "no sustained oscillation" in got["simulation_check"]
    # How COBYLA ended, beside the CLI's words for it.
    assert got["search_status"] == "converged_step" and want["message"] == "the search converged"
    assert hs.tune(hs.Scenario.load(scenario), max_evaluations=10)["search_status"] == "evaluation_limit"
    for mine, theirs in zip(got["models"], want["models"]):
        assert mine["least_damping_ratio"] == theirs["least_damping_ratio"]
        assert 0.0 < mine["least_damping_ratio"] < 1.0


@pytest.mark.parametrize("call, keyword", [
    (lambda s: hs.sweep(s, monte_carlo=4, spread={"plant.mass_kg": 20}), "spread plant.mass_kg=20"),
    (lambda s: hs.sweep(s, monte_carlo=4, spread={"plant.mass_kg": 0.1}, jobs=0), "jobs must be"),
    (lambda s: hs.sweep(s, monte_carlo=-1), "monte_carlo must be"),
    (lambda s: hs.tune(s, max_evaluations=3), "max_evaluations must be"),
    (lambda s: hs.tune(s, min_gain_margin_db=-1), "min_gain_margin_db must be"),
    (lambda s: hs.compare(s, controllers=["zz"]), "controllers: \"zz\" is unknown"),
])
def test_option_errors_name_the_keyword_not_the_clis_flag(call, keyword):
    with pytest.raises(ValueError) as e:
        call(hs.Scenario())
    assert keyword in str(e.value)
    assert "--" not in str(e.value)


def test_a_scenario_is_a_scenario_or_a_path(examples):
    path = examples / "paper_mcu.toml"
    assert hs.simulate(path).metrics == hs.simulate(hs.Scenario.load(path)).metrics
    with pytest.raises(TypeError, match=r"^simulate\(\): scenario must be a hydroservo.Scenario"):
        hs.simulate(3)


def test_an_experiment_error_names_its_keyword_not_a_like_named_flag():
    # The CLI's --freqs-hz is Python's frequencies_hz, not freqs_hz.
    with pytest.raises(ValueError, match=r"^frequencies_hz: 5 Hz is given more than once"):
        hs.experiment(hs.Scenario(), signal="multisine", frequencies_hz=[5.0, 5.0])
