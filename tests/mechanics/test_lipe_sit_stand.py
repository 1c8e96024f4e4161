"""LIPE on its wearer for posture transfer (mechanics/lipe_sit_stand.py): masses, forward
kinematics against Winter's landmarks, the seated static equilibrium (floor + seat + crutches
carry the modelled weight), the gas-spring outputs against mechanics/gas_spring.py and the
wearer's plan (knee and ankle move in stage 2 only)."""

from __future__ import annotations

import math

import pytest

from controller.posture_reference import PostureSequencer
from controller.posture_transfer import PostureTransferParams
from mechanics import winter as w
from mechanics.lipe_sit_stand import G_MPS2, LipeSitStand, LipeSitStandParams, PosturePlan

DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def params():
    return LipeSitStandParams.from_yaml(wearer_mass_kg=70.0, wearer_height_m=1.75)


@pytest.fixture(scope="module")
def seated(params):
    m = LipeSitStand(params, 1e-3, reflected_inertia_kgm2=8.33)
    m.initialize(0.0)
    yield m
    m.terminate()


def test_masses_and_standing_landmarks(params):
    assert params.total_mass_kg == pytest.approx(70.0 + 13.0, abs=1e-9)  # REFERENCE: ~13 kg exo
    m = LipeSitStand(params)
    _, pk, ph, psh, th = m.forward(0.0, 0.0, 0.0)
    H = 1.75
    assert pk[1] == pytest.approx((w.ANKLE_HEIGHT_FRACTION + w.SHANK_LENGTH_FRACTION) * H)
    assert ph[1] == pytest.approx(w.HIP_HEIGHT_FRACTION * H, abs=0.002)  # 0.530 H (Winter)
    assert psh[1] == pytest.approx(w.SHOULDER_HEIGHT_FRACTION * H, abs=0.002)  # 0.818 H
    assert th == (0.0, 0.0, 0.0) and psh[0] == 0.0
    # seated: thighs horizontal (ankle 10 deg, knee 100 deg), the hip behind the knee
    _, pk, ph, _, (ths, tht, _) = m.forward(100 * DEG, 100 * DEG, 10 * DEG)
    assert ph[1] == pytest.approx(pk[1]) and ph[0] < pk[0]


def test_seated_equilibrium_floor_seat_and_crutches_carry_the_weight(seated, params):
    y = seated.y
    weight = params.total_mass_kg * G_MPS2  # the feet (part of the floor) weigh on the soles
    support = y[12] + y[13] + y[18] + y[19] + y[20]  # feet, seat, both crutches
    assert support == pytest.approx(weight, rel=0.02)
    assert y[18] > 0.4 * weight  # the seat carries most of it
    assert y[12] > 0.0 and y[13] > 0.0 and y[19] > 0.0
    # the posture held: hips at 100, knees near 100 deg, ankles near 10 deg
    assert y[0] == pytest.approx(100 * DEG, abs=1.5 * DEG)
    assert y[2] == pytest.approx(100 * DEG, abs=1.5 * DEG)
    assert y[4] == pytest.approx(10 * DEG, abs=1.0 * DEG)


def test_gas_spring_outputs_are_the_springs_law(seated):
    y = seated.y
    for side in range(2):
        tau, f, s = seated.spring.evaluate(y[2 + side], y[8 + side], True)
        assert (y[23 + side], y[25 + side], y[27 + side]) == pytest.approx((f, s, tau))
    assert y[27] < -5.0  # seated at ~100 deg: ~8 N m of extension assist
    # the COP: the foot's moment balance about the ankle, x_cop fn = ankle spring torque
    # + the foot's weight at its COM - ankle height x tangential force (at rest: no damping)
    jt, wb = seated.params.joints, w.winter_body(70.0, 1.75)
    m_f = wb.foot.mass_kg + seated.params.exo.foot_kg
    moment = (
        jt.ankle_stiffness_Nm_per_rad * y[4]
        + m_f * G_MPS2 * wb.foot_geometry.com_x_m
        + wb.foot_geometry.sole_y_m * y[14]
    )
    assert y[16] == pytest.approx(moment / y[12], rel=0.05)
    assert wb.foot_geometry.heel_x_m < y[16] < wb.foot_geometry.toe_tip_x_m


def test_the_plan_moves_the_knee_in_stage_2_only(params):
    cp = PostureTransferParams()
    plan = PosturePlan(PostureSequencer(cp), [(0.0, 0), (1.0, 1)], params.posture)
    po = params.posture
    assert plan.at(0.5) == pytest.approx(
        (cp.hip_sit_rad, po.knee_sit_deg * DEG, po.ankle_sit_deg * DEG)
    )
    t1, t2 = 1.0 + cp.stage1_s, 1.0 + cp.stage1_s + cp.stage2_s
    mid1 = plan.at(1.0 + 0.5 * cp.stage1_s)
    assert mid1[1] == po.knee_sit_deg * DEG and mid1[0] < cp.hip_sit_rad  # hip first
    assert plan.at(t1 + 0.5 * cp.stage2_s)[1] == pytest.approx(0.5 * po.knee_sit_deg * DEG)
    mid3 = plan.at(t2 + 0.5 * cp.stage3_s)
    assert mid3[1] == 0.0 and mid3[0] > 0.0  # the hip exits last
    assert plan.at(t2 + cp.stage3_s + 0.1) == pytest.approx((0.0, 0.0, po.ankle_stand_deg * DEG))
    assert plan.holding_standing()
