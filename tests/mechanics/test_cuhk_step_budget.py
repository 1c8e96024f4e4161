"""bench/cuhk_exo_step_budget.py: the kinematic budget of the published offline gait on the
CUHK-EXO model's segments (docs/cuhk_exo.md, "Step length"), against figures by hand."""

import math

import pytest

from controller.odom import OdomParams
from mechanics.winter import winter_body


def test_cuhk_step_budget_against_the_hand_figures(bench_script):
    b = bench_script("cuhk_exo_step_budget").budget(66.0)
    wb = winter_body(66.0, 1.70)
    leg = wb.thigh.length_m + wb.shank.length_m
    p = OdomParams()
    # SLSP, trunk upright: the stance hip 0 -> -8 deg (half of rear_hip) carries the hip
    # leg x sin(8 deg) over the stance ankle (0.116 m)
    assert b["slsp"]["hip_start"] == pytest.approx(0.0, abs=2e-3)
    assert b["slsp"]["hip_end"] == pytest.approx(leg * math.sin(-0.5 * p.rear_hip_rad), abs=2e-3)
    # the swing ankle at hip 15 / knee 15 deg (shank vertical): hip + thigh x sin(15 deg)
    step = leg * math.sin(-0.5 * p.rear_hip_rad) + wb.thigh.length_m * math.sin(math.radians(15))
    assert b["step_m"] == pytest.approx(step, abs=2e-3)
    # the COG travels about 0.15 m; the desired area (12 % of the 0.35 m line) is 0.042 m
    assert 0.13 < b["slsp"]["cog_travel"] < 0.16
    assert b["slsp"]["area_width"] == pytest.approx(0.12 * 0.35)
    # DLSP end, feet flat: each leg tilted asin(step / 2 / leg), the trunk pitched back by it
    d = b["dlsp_end"]
    half = math.degrees(math.asin(0.5 * b["step_m"] / leg))
    assert d["trunk_pitch_back_deg_feet_flat"] == pytest.approx(half, abs=0.1)
    # trunk upright, front leg vertical: the rear ankle leg x (1 - cos 16 deg) higher
    assert d["rear_ankle_rise_m_trunk_upright"] == pytest.approx(
        leg * (1.0 - math.cos(p.rear_hip_rad)), abs=1e-3
    )
    assert d["ankle_spring_heel_off_load_N"] < 20.0  # the spring lifts an unloaded heel only
