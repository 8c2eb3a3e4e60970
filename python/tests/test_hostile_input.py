"""Issue 32's crashes and raw messages from Python: each input is refused with a message naming
it, and the interpreter goes on (or exits cleanly)."""

import os
import subprocess
import sys

import pytest

import hydroservo as hs


def test_identify_files_with_no_file_is_refused():
    with pytest.raises(ValueError, match="no record files"):
        hs.identify_files([])


def test_a_record_that_is_not_a_triple_is_named_not_cast():
    t = [0.1 * i for i in range(100)]
    with pytest.raises(TypeError, match=r"record 1: expected a \(t_s, u, y\) tuple of arrays, got 1"):
        hs.identify(t, t, t, order=1, more_records=[1])


def test_a_dict_that_contains_itself_is_refused():
    d = {"plant": {}}
    d["plant"]["again"] = d
    with pytest.raises(ValueError, match="nest more than 32 deep"):
        hs.Scenario.from_dict(d)


def test_dicts_nested_20000_deep_are_refused():
    d = {}
    inner = d
    for _ in range(20000):
        inner["a"] = {}
        inner = inner["a"]
    with pytest.raises(ValueError, match=r"a\.a\.a.*nest more than 32 deep"):
        hs.Scenario.from_dict(d)


def test_an_integer_beyond_64_bits_is_named_not_cast():
    with pytest.raises(ValueError, match=r"plant.mass_kg = 10{30}: an integer beyond 64 bits"):
        hs.Scenario.from_dict({"plant": {"mass_kg": 10**30}})


def test_a_scenario_nested_to_the_bound_is_read_as_before():
    s = hs.Scenario.from_dict({"plant": {"mass_kg": 20.0}})
    assert s.to_dict() == {"plant": {"mass_kg": 20.0}}


def test_a_million_jobs_are_refused_by_their_keyword():
    with pytest.raises(ValueError, match=r"jobs must be in \[1, 4096\] \(threads\), not 1000000"):
        hs.sweep(hs.Scenario(), vary={"plant.mass_kg": [10, 20]}, jobs=10**6)


def test_a_grid_of_2_to_the_64_runs_is_refused():
    # Refused by its size, before any key is looked up.
    with pytest.raises(ValueError, match=r"vary: the grid holds 16 x 16 .* x 16 = 1.84e\+19 runs; "
                                         r"a study runs at most 1000000000"):
        hs.sweep(hs.Scenario(), vary={f"k{i}": [float(v) for v in range(16)] for i in range(16)})


def test_a_spread_that_is_not_a_number_is_named():
    with pytest.raises(TypeError, match=r"spread\[plant.mass_kg\] = 'x'"):
        hs.sweep(hs.Scenario(), monte_carlo=2, spread={"plant.mass_kg": "x"})


DAEMON_SCRIPT = r"""
import threading, time
import hydroservo as hs
def study():
    hs.sweep(hs.Scenario(), monte_carlo=100000, spread={"plant.mass_kg": 0.1}, jobs=2)
threading.Thread(target=study, daemon=True).start()
time.sleep(1.0)
print("buffered, not flushed")
"""


def test_a_daemon_thread_in_a_sweep_at_exit_neither_aborts_nor_loses_output():
    p = subprocess.run([sys.executable, "-c", DAEMON_SCRIPT], capture_output=True, text=True,
                       env=os.environ, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "buffered, not flushed\n"
    assert "Traceback" not in p.stderr
