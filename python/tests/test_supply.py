"""A press fed by a pump, relief valve and accumulator (examples/press_with_pump.toml) from Python."""

import numpy as np
import pytest

import hydroservo as hs


def test_press_with_pump_sags_on_the_approach_and_spills_through_the_relief_in_the_dwell(examples):
    r = hs.simulate(hs.Scenario.load(examples / "press_with_pump.toml"))
    t, p_s = r["t_s"], r["supply_pressure_pa"]
    pump, relief, valve = r["pump_flow_m3_s"], r["relief_flow_m3_s"], r["valve_supply_flow_m3_s"]
    # At rest the pump's whole flow leaves through the relief, above its 10 MPa cracking pressure.
    assert relief[0] == pytest.approx(pump[0], rel=1e-9)
    assert 10e6 < p_s[0] < 11e6
    # The approach draws more than the 6 L/min pump gives: the accumulator makes it up, p_s sags.
    approach = (t > 0.3) & (t < 1.1)
    assert np.all(valve[approach] > pump[approach])
    assert p_s[approach].min() < 9e6
    assert r["accumulator_oil_volume_m3"][approach][-1] < r["accumulator_oil_volume_m3"][0]
    # The valve's draw is exactly what its P-A and P-B edges pass.
    np.testing.assert_array_equal(valve, r["q_pa_m3_s"] + r["q_pb_m3_s"])
    # The press still holds its 5 kN.
    assert r.metrics["press"]["verdict"] == "held"
