"""params, linearize, analyze, step_response, bode, c2d against scipy.signal (independent code)."""

import numpy as np
import pytest
from scipy import signal

import hydroservo as hs

EQ11 = ([9272.0], [1.0, 205.5, 10560.0, 0.0])


def relative_close(got, want, rtol):
    scale = np.max(np.abs(want))
    np.testing.assert_allclose(got, want, rtol=0, atol=rtol * scale)


def test_params_of_the_paper_plant():
    p = hs.params(hs.Scenario())
    assert p["kind"] == "load_pressure"
    assert p["parameters"]["mass_kg"] == 9.19 and p["units"]["mass_kg"] == "kg"
    q = p["parameters"]
    # derived quantities by their defining formulas
    assert p["derived"]["stall_force_n"] == pytest.approx(q["supply_pressure_pa"] * q["piston_area_m2"])
    w_h = np.sqrt(4 * q["bulk_modulus_pa"] * q["piston_area_m2"] ** 2 / (q["total_volume_m3"] * q["mass_kg"]))
    assert p["derived"]["hydraulic_natural_frequency_rad_s"] == pytest.approx(w_h)


def test_params_of_the_two_chamber_plant(examples):
    p = hs.params(hs.Scenario.load(examples / "press_single_rod.toml"))
    assert p["kind"] == "two_chamber" and "extend_stall_force_n" in p["derived"]


def test_linearize_state_space_and_transfer_function_agree_with_ss2tf():
    lin = hs.linearize(hs.Scenario())
    assert lin.A.shape == (5, 5) and lin.B.shape == (5, 1) and lin.C.shape == (1, 5)
    num, den = signal.ss2tf(lin.A, lin.B, lin.C, lin.D)
    num = np.trim_zeros(num[0] / den[0], "f")
    den = den / den[0]
    relative_close(lin.den / lin.den[0], den, 1e-9)
    # ss2tf leaves rounding-size leading coefficients: compare the last len(ours) ones
    ours = lin.num / lin.den[0]
    relative_close(ours, num[-len(ours):], 1e-7)
    assert np.all(np.abs(num[: len(num) - len(ours)]) <= 1e-7 * np.max(np.abs(num)))


def test_linearized_step_response_matches_scipy_lti():
    lin = hs.linearize(hs.Scenario())
    t, y = hs.step_response(lin.num, lin.den, t_final_s=0.2, points=401)
    _, y_ss = signal.step(signal.lti(lin.A, lin.B, lin.C, lin.D), T=t)
    _, y_tf = signal.step(signal.lti(lin.num, lin.den), T=t)
    relative_close(y, y_ss, 1e-6)
    relative_close(y, y_tf, 1e-6)


def test_linearized_plant_under_lsim_matches_our_forced_response():
    # a PD closed around the linearized plant, a held ramp input: scipy's lsim against our step
    lin = hs.linearize(hs.Scenario())
    closed = hs.analyze(lin.num, lin.den, controller={"kp": 1000.0, "kd": 7.4})["closed_loop"]
    t, y = hs.step_response(closed["num"], closed["den"], t_final_s=0.3, points=601)
    _, y_lsim, _ = signal.lsim(signal.lti(closed["num"], closed["den"]), np.ones_like(t), t)
    relative_close(y, y_lsim, 1e-6)


@pytest.mark.parametrize("num, den", [EQ11, ([1.0, 3.0], [1.0, 2.0, 5.0])])
def test_bode_matches_scipy(num, den):
    w = np.logspace(-1, 4, 200)
    mag, phase = hs.bode(num, den, w)
    _, mag_s, phase_s = signal.bode(signal.lti(num, den), w)
    np.testing.assert_allclose(mag, mag_s, atol=1e-9)
    wrapped = (phase - phase_s + 180.0) % 360.0 - 180.0
    np.testing.assert_allclose(wrapped, 0.0, atol=1e-9)
    if den[-1] == 0.0:
        assert phase[0] == pytest.approx(-90.0, abs=1.0)  # one integrator, unwrapped from -90


def test_analyze_poles_and_phase_margin_by_scipy():
    r = hs.analyze(*EQ11, controller={"kp": 10.0, "kd": 0.074})
    loop, closed = r["open_loop"], r["closed_loop"]
    want_den = np.polyadd(EQ11[1], np.polymul([0.074, 10.0], EQ11[0]))
    np.testing.assert_allclose(np.sort_complex(closed["poles"]), np.sort_complex(np.roots(want_den)),
                               rtol=1e-9)
    m = loop["margins"]
    _, h = signal.freqs(loop["num"], loop["den"], worN=[m["gain_crossover_rad_s"]])
    assert abs(h[0]) == pytest.approx(1.0, rel=1e-9)
    assert m["phase_margin_deg"] == pytest.approx(180.0 + np.degrees(np.angle(h[0])), abs=1e-7)
    assert closed["stable"] and r["routh"]["stable"]
    lo, hi = r["routh"]["kp_stable_range"]
    assert lo < 10.0 < hi


def test_analyze_step_metrics_from_scipy_step():
    r = hs.analyze([1.0], [1.0, 1.0, 1.0])  # zeta = 0.5, wn = 1: overshoot exp(-pi/sqrt(3))
    # unity feedback around it: 1 / (s^2 + s + 2)
    t, y = signal.step(signal.lti([1.0], [1.0, 1.0, 2.0]), T=np.linspace(0, 40, 400001))
    step = r["closed_loop"]["step"]
    assert step["steady_state"] == pytest.approx(0.5, rel=1e-12)
    assert step["peak"] == pytest.approx(y.max(), rel=1e-6)
    assert step["overshoot_percent"] == pytest.approx(100 * (y.max() - 0.5) / 0.5, rel=1e-5)


def test_analyze_refuses_bad_input():
    with pytest.raises(ValueError, match="num"):
        hs.analyze([np.nan], [1.0, 1.0])
    with pytest.raises(ValueError, match="unknown key kq"):
        hs.analyze(*EQ11, controller={"kq": 1.0})
    with pytest.raises(ValueError):
        hs.analyze([1.0, 2.0, 3.0], [1.0, 1.0])  # improper
    with pytest.raises(ValueError, match="rise_limits"):
        hs.analyze(*EQ11, rise_limits=(0.9, 0.1))


def pad_left(p, n):
    return np.concatenate([np.zeros(n - len(p)), p])


@pytest.mark.parametrize("ours, theirs", [("zoh", "zoh"), ("foh", "foh"), ("tustin", "bilinear"),
                                          ("bilinear", "bilinear"), ("backward_euler", "backward_diff")])
@pytest.mark.parametrize("num, den, dt", [(*EQ11, 1e-3), ([1.0, 3.0], [1.0, 2.0, 5.0], 0.1)])
def test_c2d_matches_scipy_cont2discrete(ours, theirs, num, den, dt):
    num_z, den_z = hs.c2d(num, den, dt, method=ours)
    num_s, den_s, _ = signal.cont2discrete((num, den), dt, method=theirs)
    num_s = np.asarray(num_s).ravel() / den_s[0]
    den_s = np.asarray(den_s) / den_s[0]
    n = max(len(num_s), len(num_z))
    relative_close(pad_left(num_z, n), pad_left(num_s, n), 1e-8)
    relative_close(den_z, den_s, 1e-10)


def test_c2d_refuses_an_unknown_method():
    with pytest.raises(ValueError, match="zoh"):
        hs.c2d(*EQ11, 1e-3, method="impulse")
    with pytest.raises(ValueError, match="sample"):
        hs.c2d(*EQ11, -1.0)


def test_linearize_the_two_chamber_plant_as_the_cli_does(cli, examples):
    """The steady motion and its linearization through the library functions analyze uses: the
    same transfer function as `analyze --linearize --json`, and A, B, C, D that give it (ss2tf)."""
    import json
    import subprocess

    path = examples / "press_single_rod.toml"
    lin = hs.linearize(hs.Scenario.load(path), position_m=-0.02, velocity_m_s=0.05)
    assert lin.kind == "two_chamber" and lin.A.shape == (6, 6) and lin.states[0] == "position_m"
    assert lin.operating_point["velocity_m_s"] == pytest.approx(0.05)
    assert lin.warnings == []
    out = subprocess.run([str(cli), "analyze", "--linearize", str(path), "--position-m", "-0.02",
                          "--velocity-m-s", "0.05", "--json"], check=True, capture_output=True, text=True)
    j = json.loads(out.stdout)
    assert j["operating_point"]["command_v"] == pytest.approx(lin.operating_point["command_v"], rel=1e-12)
    w = np.logspace(0, 3, 7)
    _, h_ss = signal.freqresp(signal.StateSpace(lin.A, lin.B, lin.C, lin.D), w)
    _, h_tf = signal.freqresp((lin.num, lin.den), w)
    np.testing.assert_allclose(h_tf, h_ss, rtol=1e-6)
    # At rest behind the critical centre the model holds for one direction: said, not hidden.
    rest = hs.linearize(hs.Scenario.load(path), position_m=0.0)
    assert any("valve edge" in m for m in rest.warnings)
    with pytest.raises(ValueError, match="steady motion"):
        hs.linearize(hs.Scenario.load(path), spool_position_m=1e-5)
    with pytest.raises(ValueError, match="position_m sets the two-chamber"):
        hs.linearize(hs.Scenario(), position_m=0.01)


def test_linearize_outputs_are_the_state_space_with_the_force_and_pressure_rows(examples):
    """Each output's transfer function against scipy's response of A, B with the output row
    written from the equations: F = A1 P1 - A2 P2, P1, P2 on the two-chamber plant; P_L = x3 and
    A P_L on the paper's."""
    lin = hs.linearize(hs.Scenario.load(examples / "press_single_rod.toml"), velocity_m_s=0.05)
    cap, rod = lin.states.index("cap_pressure_pa"), lin.states.index("rod_pressure_pa")
    a1, a2 = 1.2566370614359172e-3, 7.65763209312512e-4
    rows = {"force": {cap: a1, rod: -a2}, "cap_pressure": {cap: 1.0}, "rod_pressure": {rod: 1.0},
            "load_pressure": {cap: 1.0, rod: -1.0}}
    assert list(lin.outputs) == ["position", "force", "cap_pressure", "rod_pressure", "load_pressure"]
    assert lin.outputs["force"]["unit"] == "N/V"
    w = np.logspace(-1, 3.5, 9)
    for name, row in rows.items():
        c = np.zeros((1, lin.A.shape[0]))
        for i, v in row.items():
            c[0, i] = v
        _, want = signal.freqresp(signal.StateSpace(lin.A, lin.B, c, [[0.0]]), w)
        _, got = signal.freqresp((lin.outputs[name]["num"], lin.outputs[name]["den"]), w)
        np.testing.assert_allclose(got, want, rtol=1e-6, err_msg=name)
    paper = hs.linearize(hs.Scenario())
    c = np.zeros((1, 5))
    c[0, 2] = 1.0
    _, want = signal.freqresp(signal.StateSpace(paper.A, paper.B, c, [[0.0]]), w)
    for name, scale in (("load_pressure", 1.0), ("force", 2.4e-4)):
        _, got = signal.freqresp((paper.outputs[name]["num"], paper.outputs[name]["den"]), w)
        np.testing.assert_allclose(got, scale * want, rtol=1e-6, err_msg=name)
