"""simulate from Python against the CLI's signals.csv and metrics.json on the same scenario."""

import csv
import json

import numpy as np
import pytest

import hydroservo as hs
from conftest import run_cli


def read_signals_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    # float() reads fmt's shortest round-trip text back to the same double, "NaN" to NaN
    columns = np.array([[float(v) for v in row] for row in rows[1:]]).T
    return names, dict(zip(names, columns))


@pytest.mark.parametrize(
    "example", [None, "press_single_rod.toml", "paper_open_loop_sine.toml", "press_with_pump.toml"]
)
def test_simulate_equals_the_cli_bit_for_bit(cli, examples, tmp_path, example):
    args = ["simulate", "--out", tmp_path] + ([] if example is None else [examples / example])
    run_cli(cli, *args)
    names, want = read_signals_csv(tmp_path / "signals.csv")
    scenario = hs.Scenario() if example is None else hs.Scenario.load(examples / example)
    got = hs.simulate(scenario)
    assert got.names == names
    for n in names:
        assert got[n].dtype == np.float64
        if n == "t_s":
            # The CSV prints the time as the grid's decimals (0.938, 15 digits); the library
            # keeps k * output_step_s (0.9380000000000001): one unit in the last place apart.
            np.testing.assert_allclose(got[n], want[n], rtol=4e-16, atol=0, err_msg=n)
            continue
        # bit for bit: the same doubles, NaN where the CLI wrote NaN
        np.testing.assert_array_equal(got[n], want[n], err_msg=n)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    solver = metrics.pop("solver")
    assert got.counters == solver
    assert got.metrics == metrics


def test_result_access():
    r = hs.simulate(hs.Scenario())
    assert r.t_s[0] == 0.0 and r.t_s[-1] == pytest.approx(1.0)
    assert len(r) == len(r.t_s) == 1001
    assert "position_m" in r and "nonsense" not in r
    with pytest.raises(KeyError, match="position_m"):
        r["nonsense"]
    assert r.counters["steps"] > 0 and r.counters["method"] == "dopri5"
    # the paper's 39 mm step settles close to its target
    assert r.metrics["final_position_m"] == pytest.approx(0.039, abs=1e-3)


def test_to_pandas_or_a_clear_import_error():
    r = hs.simulate(hs.Scenario())
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            r.to_pandas()
        return
    df = r.to_pandas()
    np.testing.assert_array_equal(df["position_m"].to_numpy(), r["position_m"])


def test_a_diverging_run_is_a_runtime_error():
    s = hs.Scenario.from_dict({"solver": {"max_steps": 10}})
    with pytest.raises(RuntimeError):
        hs.simulate(s)


def test_warnings_reach_python_as_the_cli_prints_them():
    # Issue 25.6 and 25.2: a unit slip and a press that does not hold its force were printed by
    # the CLI alone; a Python user saw neither.
    s = hs.Scenario.from_dict({"plant": {"kind": "two_chamber", "bulk_modulus_pa": 14000.0}})
    with pytest.warns(RuntimeWarning, match=r"bulk_modulus_pa = 14000 Pa is below 1e\+07 Pa"):
        r = hs.simulate(s)
    assert any("bar or MPa typed as Pa" in w for w in r.warnings)
    quiet = hs.simulate(hs.Scenario())
    assert quiet.warnings == []


def test_a_run_that_stops_raises_its_status_and_keeps_its_signals():
    # rk4 steps of 5 ms on the continuous PD: beyond rk4's stability for w_h = 608 rad/s.
    s = hs.Scenario.from_dict({"controller": {"kind": "pd_continuous"},
                               "solver": {"method": "rk4", "fixed_step_s": 5e-3},
                               "simulation": {"output_step_s": 1e-2}})
    with pytest.raises(hs.SimulationError, match="the load pressure left") as stop:
        hs.simulate(s)
    e = stop.value
    assert isinstance(e, RuntimeError)
    assert e.status == "out_of_bounds"
    r = e.result
    assert r.status == "out_of_bounds"
    assert 0.0 < e.time_s < 1.0 and r.t_s[-1] == e.time_s
    # The last row holds the state that broke the bound, |P_L| > 2 P_s.
    assert abs(r["load_pressure_pa"][-1]) > 2 * hs.params(s)["parameters"]["supply_pressure_pa"]
    np.testing.assert_allclose(np.diff(r.t_s[:-1]), 1e-2, rtol=1e-9)
    # The rows before it are those of the same run cut short before the stop.
    whole = hs.simulate(s.with_overrides({"simulation.duration_s": float(r.t_s[-2])}))
    np.testing.assert_array_equal(whole["position_m"], r["position_m"][:-1])
    assert whole.status == "completed" == whole.metrics["status"]
    with pytest.raises(hs.SimulationError) as work:
        hs.simulate(hs.Scenario.from_dict({"solver": {"max_steps": 10}}))
    assert work.value.status == "too_much_work"
    assert work.value.result.counters["steps"] == 11
