"""The patient-arm model of the CUHK-EXO mechanics (mechanics/patient_arms.py): its gait
clock is the odom controller's timing, its COM law pushes as documented, and inside the
model it reproduces the stand-alone harness (bench/cuhk_exo_walk.py) exactly."""

import math
from types import SimpleNamespace

import pytest

from controller.odom import Odom, OdomParams, offline_reference
from mechanics.cuhk_exo import CuhkExo, CuhkExoParams
from mechanics.patient_arms import DLSP, GaitClock, PatientArmParams, PatientArms

H = 1e-3


@pytest.mark.parametrize("first_swing", [0, 1])
def test_cuhk_gait_clock_is_the_odom_reference_timing(first_swing):
    p = OdomParams(first_swing=first_swing)
    clock = GaitClock(first_swing=first_swing, walk_start_s=1.5)
    for k in range(0, 30000, 7):
        t = 1.5 + k * H
        g = offline_reference(p, t - 1.5)
        half, u, support = clock.at(t)
        assert support == g.support
        assert u == (g.phase if g.phase < 0.5 else g.phase - 0.5)
        assert half == math.floor((t - 1.5) / p.step_period_s)
    assert clock.at(1.0) == (-1, 0.0, DLSP)  # before the walk: standing
    assert GaitClock(walk_start_s=None).at(100.0) == (-1, 0.0, DLSP)


def _arms(com_x, com_vx, tips, feet, support):
    """PatientArms on a stand-in model (only what the COM law reads)."""
    cr = SimpleNamespace(hand_stiffness_N_per_m=2e4, hand_damping_Ns_per_m=2000.0,
                         link_com_fraction=0.35, shoulder_stiffness_Nm_per_rad=600.0)  # fmt: skip
    model = SimpleNamespace(
        params=SimpleNamespace(crutches=cr), crutch_length_m=1.4, total_mass_kg=100.0 / 9.81,
        _wb=SimpleNamespace(hat=SimpleNamespace(length_m=0.5)), _trunk_com=0.2, _lean=0.07,
        u=[0.0] * 11, y=[0.0] * 20 + list(feet),
    )  # fmt: skip
    a = PatientArms(model, PatientArmParams(com_frac_dlsp=0.25), GaitClock(), H)
    a.support = support
    g = {"com_x": com_x, "com_vx": com_vx,
         "crutch": [{"tip": (x, 0.0), "angle": 0.0} for x in tips]}  # fmt: skip
    return a, g


def test_cuhk_com_law_holds_the_com_at_its_lever_share():
    # DLSP: front ankle 0.2, tips 0.6, COM at the 25 % target 0.3 at rest: each of the two
    # crutches carries half of the lever-rule share W (0.3 - 0.2) / 0.4 = 25 N (W = 100 N)
    a, g = _arms(0.3, 0.0, (0.6, 0.6), (0.0, 0.2), DLSP)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(12.5)
    # the COM 1 cm ahead of its target: + 6000 N/m x 0.01 m more push (shared)
    a, g = _arms(0.31, 0.0, (0.6, 0.6), (0.0, 0.2), DLSP)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(0.5 * (27.5 + 60.0))
    # moving forward: + kv v
    a, g = _arms(0.3, 0.01, (0.6, 0.6), (0.0, 0.2), DLSP)
    assert a.com_law_force(g, 1, [0, 1], True) == pytest.approx(0.5 * (25.0 + 15.0))
    # behind the target the push drops to the minimum 0.02 W, never below
    a, g = _arms(0.25, 0.0, (0.6, 0.6), (0.0, 0.2), DLSP)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(2.0)
    # SLSP of the left leg (support 1): the stance ankle and the 36 % target
    a, g = _arms(0.0 + 0.36 * 0.6, 0.0, (0.6, 0.6), (0.0, 0.3), 1)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(0.5 * 100.0 * 0.36)
    # a crutch tip behind the COM only carries the minimum; one planted crutch carries all
    a, g = _arms(0.3, 0.0, (0.1, 0.6), (0.0, 0.2), DLSP)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(2.0)
    assert a.com_law_force(g, 1, [0, 1], True) == pytest.approx(25.0)


def test_cuhk_brace_law_pushes_the_lever_share_and_a_late_weak_reaction():
    # arm_law 1 in SLSP of the left leg: stance ankle 0.0, tips 0.6, W = 100 N, target
    # 0.36 x 0.6 = 0.216.  The push = the lever-rule share W (x - x_f) / span (not a servo)
    # + react_kx (x_late - x_des) + react_kv v_late, the COM seen react_delay_s late
    a, g = _arms(0.3, 0.2, (0.6, 0.6), (0.0, 0.3), 1)
    a.p = PatientArmParams(arm_law=1, react_kx_N_per_m=1500.0, react_kv_Ns_per_m=300.0)
    a.bracing = True
    g["com_late"] = (0.25, 0.1)  # where the COM was 0.2 s ago
    share = 100.0 * 0.3 / 0.6
    react = 1500.0 * (0.25 - 0.216) + 300.0 * 0.1
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(0.5 * (share + react))
    # the COM seen late behind its target: the reaction lowers the push, at least 0.02 W
    g["com_late"] = (0.1, -0.5)
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(2.0)
    # not bracing (DLSP, front ankle 0.3, span 0.3): the COM servo as before, on the COM now
    a.bracing = False
    a.support = DLSP
    g["com_x"] = 0.45
    fv = 100.0 * 0.15 / 0.3 + 6000.0 * (0.45 - 0.3 - 0.36 * 0.3) + 1500.0 * 0.2
    assert a.com_law_force(g, 0, [0, 1], True) == pytest.approx(0.5 * fv)
    with pytest.raises(ValueError, match="arm_law"):
        PatientArmParams(arm_law=2)


def test_cuhk_arm_params_are_checked():
    with pytest.raises(ValueError, match="swing"):
        PatientArmParams(swing0_start_u=0.4, swing0_end_u=0.3)
    with pytest.raises(ValueError, match="push"):
        PatientArmParams(min_push_fraction=0.5)


def test_cuhk_arms_in_the_model_reproduce_the_harness(bench_script):
    """3.6 s (start ramp, first step, the first crutch lift-off at 3.24 s): the model with its
    arms in their old form (the controller's clock, no trunk hold, DLSP target 25 %) and the
    odom Python reference = bench/cuhk_exo_walk.py's best command."""
    import dataclasses

    seconds = 3.6
    walk = bench_script("cuhk_exo_walk")
    arm = walk.ArmParams(axial="force", shoulder="pin", com_law=(6000.0, 1500.0, 0.36, 0.25))
    trace = []
    walk.run(arm, OdomParams(), seconds, verbose=False, trace=trace)
    par = CuhkExoParams.from_yaml()
    old = dataclasses.replace(par.arms, event_triggered=0, trunk_kp_Nm_per_rad=0.0,
                              trunk_kd_Nms_per_rad=0.0, com_frac_dlsp=0.25)  # fmt: skip
    m = CuhkExo(dataclasses.replace(par, arms=old), patient_arms=GaitClock())
    m.initialize(0.0)
    ctl = Odom(OdomParams())
    rows = []
    for k in range(round(seconds / H)):
        t = k * H
        y = m.y
        out = ctl.step(t, y[0:4], y[6:10], list(y[20:22]), y[22], y[23], 1)
        m.u[0:4] = out[0:4]
        if k % 20 == 0:  # the harness's trace: q, crutch forces, feet, tips, COP
            rows.append([round(v, 4) for v in y[:4]] + [round(v, 1) for v in y[18:20]]
                        + [round(v, 4) for v in y[20:24]])  # fmt: skip
        m.step(t, H)
    assert m.arms.swings == 1 and m.arms.state[0] == "swing"
    m.terminate()
    assert len(rows) == len(trace)
    for a, b in zip(trace, rows, strict=True):
        assert [*a[1:5], *a[9:11], *a[11:15]] == b


def test_cuhk_arms_sense_the_support_from_the_foot_loads():
    # W = 100 N: a foot counts as loaded above 25 N (foot_on_fraction 0.25), unloaded below
    # 4 N (0.04); both loaded = DLSP, one = SLSP on it (1 left, 2 right); a foot taking
    # weight again (unloaded -> loaded) is a touchdown: a new crutch episode
    a, _ = _arms(0.3, 0.0, (0.6, 0.6), (0.0, 0.2), DLSP)
    assert a.sensed == DLSP and a.episode == 0
    a._sense_support(1.0, (60.0, 10.0))  # the right foot unloading, not yet below 4 N
    assert a.sensed == DLSP
    a._sense_support(1.1, (90.0, 3.0))
    assert a.sensed == 1 and a.episode == 0  # left stance
    a._sense_support(1.2, (90.0, 20.0))  # a scuff of the swing foot: not a touchdown
    assert a.sensed == 1 and a.episode == 0
    a._sense_support(1.3, (70.0, 30.0))
    assert a.sensed == DLSP and a.episode == 1 and a.touchdown_s == 1.3


def test_cuhk_crutch_lift_off_waits_for_its_events():
    # after a touchdown at 1.3 s: crutch 0 may lift from 1.3 + 0.6 s (dlsp_settle_s) to
    # 1.3 + 3.5 s (crutch_window_s), with crutch 1 planted and carrying >= 30 N and the
    # trunk steady (|pitch rate| <= 0.3 rad/s); crutch 1 only after crutch 0 has moved
    a, g = _arms(0.3, 0.0, (0.6, 0.6), (0.0, 0.2), DLSP)
    a._sense_support(1.0, (90.0, 3.0))
    a._sense_support(1.3, (70.0, 30.0))
    g["pitch_rate"] = 0.0
    assert not a._lift_off_ready(1.8, 0, (100.0, 100.0), g)  # too early
    assert a._lift_off_ready(1.95, 0, (100.0, 100.0), g)
    assert not a._lift_off_ready(1.95, 0, (100.0, 20.0), g)  # the other crutch unloaded
    assert not a._lift_off_ready(4.9, 0, (100.0, 100.0), g)  # the window closed
    assert not a._lift_off_ready(1.95, 1, (100.0, 100.0), g)  # crutch 0 first
    g["pitch_rate"] = -0.4
    assert not a._lift_off_ready(1.95, 0, (100.0, 100.0), g)  # the trunk is moving
    g["pitch_rate"] = 0.0
    a.done[0] = a.episode
    assert a._lift_off_ready(2.5, 1, (100.0, 100.0), g)
    a.state[0] = "swing"
    assert not a._lift_off_ready(2.5, 1, (100.0, 100.0), g)  # crutch 0 still in the air
