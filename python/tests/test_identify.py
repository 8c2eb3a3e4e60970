"""identify on data that scipy simulated from a known transfer function: the coefficients back."""

import json

import numpy as np
import pytest
from scipy import signal

import hydroservo as hs
from conftest import run_cli

EQ11 = ([9272.0], [1.0, 205.5, 10560.0, 0.0])


def schroeder_multisine(t, frequencies_hz, peak):
    k = np.arange(1, len(frequencies_hz) + 1)
    phases = -np.pi * k * (k - 1) / len(frequencies_hz)
    u = np.sum(np.cos(2 * np.pi * np.outer(t, frequencies_hz) + phases), axis=1)
    return peak * u / np.max(np.abs(u))


def record(num, den, seconds=20.0, dt=1e-3, phase=0.0):
    t = np.arange(0.0, seconds + dt / 2, dt)
    u = schroeder_multisine(t + phase, np.arange(1.0, 6.01, 0.5), 1.0)
    # scipy's own zero-order-hold discretization and simulation, independent of ours
    num_z, den_z, _ = signal.cont2discrete((num, den), dt, method="zoh")
    _, y = signal.dlsim((np.ravel(num_z), den_z, dt), u)
    return t, u, y.ravel()


def test_the_paper_plant_comes_back_from_its_data():
    t, u, y = record(*EQ11)
    m = hs.identify(t, u, y, order=3, integrator=True)
    np.testing.assert_allclose(m["den"], EQ11[1], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(m["num"], EQ11[0], rtol=1e-5)
    assert m["fit_percent"] > 99.99
    assert np.sort_complex(m["poles"])[-1] == pytest.approx(0.0, abs=1e-6)  # the integrator
    assert m["output_error_status"].startswith("converged"), m["output_error_status"]


def test_identify_files_reads_the_same_record(tmp_path):
    t, u, y = record(*EQ11)
    path = tmp_path / "rig.csv"
    np.savetxt(path, np.column_stack([t * 1e3, u, y]), delimiter=",", header="time [ms],u,y",
               comments="", fmt="%.17g")
    m = hs.identify_files(path, order=3, integrator=True, time="time", input="u", output="y")
    np.testing.assert_allclose(m["den"], EQ11[1], rtol=1e-5, atol=1e-6)
    with pytest.raises(FileNotFoundError):
        hs.identify_files(tmp_path / "none.csv", order=3, integrator=True)
    with pytest.raises(ValueError, match="no column"):
        hs.identify_files(path, order=3, integrator=True)


def test_bad_arrays_are_refused_with_the_index():
    t, u, y = record(*EQ11, seconds=2.0)
    with pytest.raises(ValueError, match="same length"):
        hs.identify(t, u[:-1], y, order=3, integrator=True)
    bad = t.copy()
    bad[7] = bad[6]
    with pytest.raises(ValueError, match=r"t_s\[7\] = .* does not increase"):
        hs.identify(bad, u, y, order=3, integrator=True)
    nan = y.copy()
    nan[3] = np.nan
    with pytest.raises(ValueError, match=r"y\[3\] = nan"):
        hs.identify(t, u, nan, order=3, integrator=True)
    with pytest.raises(ValueError, match="needs at least"):
        hs.identify(t[:5], u[:5], y[:5], order=3, integrator=True)
    with pytest.raises(ValueError, match="two-dimensional|dimensions"):
        hs.identify(np.ones((3, 3)), u, y, order=3)
    with pytest.raises(TypeError):
        hs.identify("abc", u, y, order=3)
    with pytest.raises(ValueError, match="detrend|none, initial"):
        hs.identify(t, u, y, order=3, detrend="quadratic")


def test_orders_out_of_range_are_refused_in_python_names():
    t, u, y = record(*EQ11, seconds=2.0)
    # The message names Python's arguments, not the CLI's flags, and one limit for both.
    for order in (0, 11):
        with pytest.raises(ValueError, match=rf"^order={order} must be in \[1, 10\]$"):
            hs.identify(t, u, y, order=order)
    with pytest.raises(ValueError, match=r"^zeros=3 must be in \[0, 2\]"):
        hs.identify(t, u, y, order=3, zeros=3)
    with pytest.raises(ValueError) as e:
        hs.identify(t, u, y, order=0)
    assert "--" not in str(e.value)


def test_an_order_range_chooses_as_the_cli_does(tmp_path, cli):
    # A third-order plant measured with noise (fixed seed): AIC must pick 3 of 2..4, and the
    # module and the CLI, both handed the same file, the same order and coefficients.
    t, u, y = record(*EQ11, seconds=10.0)
    y = y + np.random.default_rng(23497).normal(0.0, 1e-3 * np.std(y), y.size)
    path = tmp_path / "rig.csv"
    np.savetxt(path, np.column_stack([t, u, y]), delimiter=",", header="t_s,u,y", comments="",
               fmt="%.17g")
    m = hs.identify_files(path, order=(2, 4), integrator=True, input="u", output="y")
    out = run_cli(cli, "identify", path, "--order", "2:4", "--integrator", "--input", "u",
                  "--output", "y", "--json", "--bode-file", tmp_path / "bode.csv")
    c = json.loads(out.stdout)
    assert m["order"] == 3 and m["zeros"] == 0
    recommended = [o for o in c["order_selection"] if o["recommended"]]
    assert [o["poles"] for o in recommended] == [3]
    assert [o["poles"] for o in m["order_selection"] if o["recommended"]] == [3]
    np.testing.assert_allclose(m["den"], c["denominator"], rtol=1e-12)
    np.testing.assert_allclose(m["num"], c["numerator"], rtol=1e-12)
    np.testing.assert_allclose([o["aic"] for o in m["order_selection"]],
                               [o["aic"] for o in c["order_selection"]], rtol=1e-12)
    np.testing.assert_allclose(m["den"], EQ11[1], rtol=1e-2, atol=1e-6)
    # One order is a range of one, recommended.
    single = hs.identify_files(path, order=3, integrator=True, input="u", output="y")
    assert [o["recommended"] for o in single["order_selection"]] == [True]
    np.testing.assert_allclose(single["den"], m["den"], rtol=1e-12)


def test_an_order_range_is_checked_in_python_names():
    t, u, y = record(*EQ11, seconds=2.0)
    with pytest.raises(ValueError, match=r"^order=\(4, 2\): low must not exceed high$"):
        hs.identify(t, u, y, order=(4, 2))
    with pytest.raises(ValueError, match=r"^order=\(2, 11\) must be in \[1, 10\]$"):
        hs.identify(t, u, y, order=(2, 11))
    with pytest.raises(ValueError, match=r"^zeros=3 must be in \[0, 2\]"):
        hs.identify(t, u, y, order=(1, 3), zeros=3)
