"""Ctrl-C stops a sweep or a long simulation cleanly: KeyboardInterrupt, soon, and the
interpreter goes on."""

import os
import signal
import subprocess
import sys
import time

def interrupted_after_s(script, *args, timeout_s=60):
    """Runs the script, sends SIGINT a second after it prints "start"; the seconds it took to
    stop on it, asserting it stopped by KeyboardInterrupt (exit 3, "interrupted")."""
    p = subprocess.Popen([sys.executable, "-c", script, *map(str, args)], stdout=subprocess.PIPE,
                         text=True, env=os.environ)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=timeout_s)
    assert p.returncode == 3, out
    assert "interrupted" in out
    return time.monotonic() - sent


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
    assert interrupted_after_s(SCRIPT) < 10.0  # the runs under way finish, no new one starts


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
    assert interrupted_after_s(SIMULATE_SCRIPT, examples / "paper_open_loop_sine.toml") < 5.0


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
    # Within one of the fit's starts or evaluations, not at its end.
    assert interrupted_after_s(IDENTIFY_SCRIPT, timeout_s=120) < 5.0
