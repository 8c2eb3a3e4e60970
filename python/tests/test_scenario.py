"""Scenario from Python: the scenario reader's checks and messages, raised as Python errors."""

import math
import re

import numpy as np
import pytest

import hydroservo as hs
from conftest import run_cli


def cli_error(cli, path):
    r = run_cli(cli, "simulate", path, "--out", path.parent / "out", check=False)
    assert r.returncode != 0
    return r.stderr.strip().removeprefix("hydroservo: error: ")


def test_load_gives_the_file_and_its_keys(examples):
    s = hs.Scenario.load(examples / "paper_mcu.toml")
    assert s.file.endswith("paper_mcu.toml")
    assert s.to_dict()["plant"]["mass_kg"] == 9.19
    assert s.plant_kind == "load_pressure"
    assert hs.Scenario.load(examples / "press_single_rod.toml").plant_kind == "two_chamber"


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot open the scenario file"):
        hs.Scenario.load(tmp_path / "none.toml")


@pytest.mark.parametrize("text", [
    "[plant]\nmass_kg = -1\n",              # breaks a rule
    "[plant]\nmas_kg = 9\n",                # unknown key
    "[plant]\nmass_kg = \"heavy\"\n",       # wrong type
    "[plant]\nmass_kg = nan\n",             # not finite
    "[controller]\nkind = \"fuzzy\"\n",     # unknown kind
    "[plant\n",                             # not TOML
])
def test_a_bad_file_raises_the_clis_message(cli, tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError) as e:
        hs.Scenario.load(path)
    assert str(e.value) == cli_error(cli, path)


@pytest.mark.parametrize("d, key", [
    ({"plant": {"mass_kg": -1.0}}, "mass_kg"),
    ({"plant": {"mass_kg": math.nan}}, "mass_kg"),
    ({"plant": {"mas_kg": 9.0}}, "mas_kg"),
    ({"plant": {"mass_kg": "heavy"}}, "mass_kg"),
    ({"solver": {"method": "euler"}}, "method"),
    ({"simulation": {"duration_s": 0.0}}, "duration_s"),
])
def test_from_dict_raises_value_error_naming_the_key(d, key):
    with pytest.raises(ValueError, match=key):
        hs.Scenario.from_dict(d)


def test_from_dict_refuses_values_toml_cannot_hold():
    with pytest.raises(TypeError, match="plant.mass_kg"):
        hs.Scenario.from_dict({"plant": {"mass_kg": object()}})
    with pytest.raises(TypeError, match="keys must be str"):
        hs.Scenario.from_dict({"plant": {1: 2.0}})


def test_from_dict_reads_as_the_file_does(examples):
    from_file = hs.Scenario.load(examples / "press_single_rod.toml")
    from_dict = hs.Scenario.from_dict(from_file.to_dict())
    assert from_dict.to_dict() == from_file.to_dict()
    a, b = hs.simulate(from_file), hs.simulate(from_dict)
    assert a.names == b.names
    for n in a.names:
        np.testing.assert_array_equal(a[n], b[n])


def test_numpy_scalars_are_numbers():
    s = hs.Scenario.from_dict({"plant": {"mass_kg": np.float64(20.0)},
                               "sensor": {"adc_bits": np.int64(12)}})
    assert s.to_dict()["plant"]["mass_kg"] == 20.0
    assert s.to_dict()["sensor"]["adc_bits"] == 12


def test_with_overrides_checks_as_the_sweep_does(examples):
    s = hs.Scenario.load(examples / "paper_mcu.toml")
    heavy = s.with_overrides({"plant.mass_kg": 20})
    assert heavy.to_dict()["plant"]["mass_kg"] == 20.0
    assert s.to_dict()["plant"]["mass_kg"] == 9.19  # a value: the original is unchanged
    with pytest.raises(ValueError, match="mass_kg"):
        s.with_overrides({"plant.mass_kg": -1})
    with pytest.raises(ValueError, match="mass_kg"):
        s.with_overrides({"plant.mass_kg": math.nan})
    with pytest.raises(ValueError, match=r"unknown key \"mass\" in \[plant\]"):
        s.with_overrides({"plant.mass": 3})
    with pytest.raises(ValueError, match="give the table and the key"):
        s.with_overrides({"mass_kg": 3})
    with pytest.raises(TypeError, match="must be a number"):
        s.with_overrides({"plant.mass_kg": "20"})


def test_an_override_changes_the_run_as_the_file_would(tmp_path, examples):
    text = (examples / "paper_mcu.toml").read_text().replace("mass_kg = 9.19", "mass_kg = 20.0")
    path = tmp_path / "heavy.toml"
    path.write_text(text)
    a = hs.simulate(hs.Scenario.load(path))
    b = hs.simulate(hs.Scenario.load(examples / "paper_mcu.toml").with_overrides({"plant.mass_kg": 20}))
    np.testing.assert_array_equal(a["position_m"], b["position_m"])


def test_the_default_scenario_is_the_clis():
    s = hs.Scenario()
    assert s.to_dict() == {}
    assert s.duration_s == 1.0 and s.output_step_s == 1e-3


def test_controller_kinds_list_what_the_reader_accepts():
    kinds = {k["name"]: k for k in hs.controller_kinds()}
    assert len(kinds) == 12 and {"pd_microcontroller", "open_loop", "press_cycle"} <= set(kinds)
    pd = {k["key"]: k for k in kinds["pd_microcontroller"]["keys"]}
    assert pd["sample_period_s"]["default"] == "0.001" and pd["sample_period_s"]["rule"] == "> 0"
    # Each key's default is the reader's: the default scenario's PD is the table's.
    s = hs.Scenario.from_dict({"controller": {k: float(pd[k]["default"]) for k in ("kp_v_per_m", "kd_v_s_per_m")}})
    assert hs.simulate(s).metrics["final_position_m"] == hs.simulate(hs.Scenario()).metrics["final_position_m"]
    # A key outside the table is refused, naming the kind's keys.
    allowed = ", ".join(sorted([k["key"] for k in kinds["pd_continuous"]["keys"]] + ["kind"]))
    assert allowed == "kd_v_s_per_m, kind, kp_v_per_m, output_limit_v"
    with pytest.raises(ValueError, match=re.escape(
            f'unknown key "sample_period_s" in [controller]; allowed here: {allowed}')):
        hs.Scenario.from_dict({"controller": {"kind": "pd_continuous", "sample_period_s": 1e-3}})
