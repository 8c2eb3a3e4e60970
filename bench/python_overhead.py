"""What calling hydroservo from Python costs over the C++ library, and a 1,000-run sweep from
Python against the CLI's, on the default scenario.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py build/release/hydroservo

simulate: the same run (signals recorded, metrics computed) timed inside C++ and as a Python call
that also builds the numpy arrays and dicts, interleaved, medians of 200 pairs and of their ratios.
sweep: 1,000 Monte Carlo runs with 2 jobs, from Python and by the CLI, each best of 3; the CLI's
time is the wall time it reports for the runs (its process start and the gnuplot figure it draws
after them are left out).
"""

import re
import statistics
import subprocess
import sys
import tempfile
import time

import hydroservo as hs
from hydroservo import _core


def main():
    cli = sys.argv[1] if len(sys.argv) > 1 else "hydroservo"
    s = hs.Scenario()
    for _ in range(10):
        hs.simulate(s)
    cpp, py, ratio = [], [], []
    for _ in range(200):
        c = _core._time_simulate_s(s)
        t = time.perf_counter()
        hs.simulate(s)
        p = time.perf_counter() - t
        cpp.append(c), py.append(p), ratio.append(p / c)
    print(f"simulate, default scenario: C++ {statistics.median(cpp) * 1e3:.3f} ms, "
          f"Python {statistics.median(py) * 1e3:.3f} ms, median ratio {statistics.median(ratio):.3f}")

    spread = {"plant.mass_kg": 0.1}
    python_s, cli_s = float("inf"), float("inf")
    for _ in range(3):
        t = time.perf_counter()
        table = hs.sweep(s, monte_carlo=1000, spread=spread, seed=1, jobs=2)
        python_s = min(python_s, time.perf_counter() - t)
        assert len(table["run"]) == 1000
        with tempfile.TemporaryDirectory() as out:
            r = subprocess.run([cli, "sweep", "--monte-carlo", "1000", "--spread",
                                "plant.mass_kg=0.1", "--seed", "1", "--jobs", "2", "--out", out],
                               check=True, capture_output=True, text=True)
            cli_s = min(cli_s, float(re.search(r"([0-9.]+) s wall", r.stdout).group(1)))
    print(f"sweep, 1000 runs, 2 jobs: Python {python_s:.3f} s, CLI {cli_s:.3f} s, "
          f"ratio {python_s / cli_s:.3f}")


if __name__ == "__main__":
    main()
