"""The gear's no-load torque law (electrical/gear_no_load.py) against its closed form."""

import math

import pytest

from electrical.gear_no_load import NoLoadTorque


def _law() -> NoLoadTorque:
    # T_ref 0.1 N m at n_ref, e = 0.5, beta 0.02 / K, T_ref 25 degC, comp 0.01, start 0.05
    return NoLoadTorque(0.1, 0.5, 0.02, 25.0, 0.01, 0.05)


def test_viscosity_factor_is_one_at_the_reference_temperature_and_falls_when_warm():
    law = _law()
    assert law.viscosity_factor(25.0) == 1.0
    assert law.viscosity_factor(45.0) == pytest.approx(math.exp(-0.02 * 0.5 * 20.0), rel=1e-15)
    assert law.viscosity_factor(5.0) > 1.0  # cold grease: more drag


def test_torque_follows_the_speed_power_law_above_the_breakaway():
    law = _law()
    for x in (1.0, 2.0, 4.0):
        assert law.torque(x, 1.0) == pytest.approx(0.1 * x**0.5 + 0.01, rel=1e-15)
    assert law.torque(4.0, 0.5) == pytest.approx(0.1 * 2.0 * 0.5 + 0.01, rel=1e-15)


def test_the_starting_torque_holds_at_standstill_and_low_speed():
    law = _law()
    assert law.torque(0.0, 1.0) == 0.05
    x_cross = ((0.05 - 0.01) / 0.1) ** 2  # where the curve meets the breakaway
    assert law.torque(0.5 * x_cross, 1.0) == 0.05
    assert law.torque(2.0 * x_cross, 1.0) > 0.05
