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


@pytest.mark.parametrize("example", [None, "press_single_rod.toml", "paper_open_loop_sine.toml"])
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
