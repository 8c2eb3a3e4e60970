"""Ctrl-C stops a sweep or a long simulation cleanly: KeyboardInterrupt, soon, and the
interpreter goes on."""

import os
import signal
import subprocess
import sys
import time

SCRIPT = r"""
import sys, time
import hydroservo as hs
print("start", flush=True)
t0 = time.monotonic()
try:
    hs.sweep(hs.Scenario(), monte_carlo=100000, spread={"plant.mass_kg": 0.1}, jobs=2)
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - t0), flush=True)
    sys.exit(3)
sys.exit(0)
"""


def test_ctrl_c_interrupts_a_sweep():
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True,
                         env=os.environ)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3, out
    assert "interrupted" in out
    assert time.monotonic() - sent < 10.0  # the runs under way finish, no new one starts


SIMULATE_SCRIPT = r"""
import sys, time
import hydroservo as hs
# The paper's open-loop sine for 20,000 s: some 20 s of work, 2 million output rows.
s = hs.Scenario.load(sys.argv[1]).with_overrides(
    {"simulation.duration_s": 20000.0, "simulation.output_step_s": 0.01})
print("start", flush=True)
t0 = time.monotonic()
try:
    hs.simulate(s)
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - t0), flush=True)
    sys.exit(3)
sys.exit(0)
"""


def test_ctrl_c_interrupts_a_long_simulation(examples):
    p = subprocess.Popen([sys.executable, "-c", SIMULATE_SCRIPT,
                          str(examples / "paper_open_loop_sine.toml")],
                         stdout=subprocess.PIPE, text=True, env=os.environ)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3, out
    assert "interrupted" in out
    assert time.monotonic() - sent < 5.0


IDENTIFY_SCRIPT = r"""
import sys, time
import numpy as np
import scipy.signal
import hydroservo as hs
# A broadband record of a million samples through a third-order plant: some 10 s of fitting.
rng = np.random.default_rng(4)
t = np.arange(1_000_000) * 1e-3
u = rng.standard_normal(t.size)
_, y, _ = scipy.signal.lsim(([1e4], [1.0, 60.0, 1e4, 0.0]), u, t)
print("start", flush=True)
t0 = time.monotonic()
try:
    hs.identify(t, u, y, order=3, integrator=True)
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - t0), flush=True)
    sys.exit(3)
sys.exit(0)
"""


def test_ctrl_c_interrupts_an_identification():
    p = subprocess.Popen([sys.executable, "-c", IDENTIFY_SCRIPT], stdout=subprocess.PIPE,
                         text=True, env=os.environ)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 3, out
    assert time.monotonic() - sent < 5.0  # within one of the fit's evaluations, not at its end
