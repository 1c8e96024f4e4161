"""CUHK-EXO: what the published offline gait asks of the body, kinematically (issue 21: the
step length against the published desired COP areas).  No simulation: the model's segments
(Winter + exoskeleton links, mechanics/cuhk_exo.py) posed by odom's offline reference
(controller/odom.py), feet flat, knees as the reference says.

    PYTHONPATH=. .venv/bin/python bench/cuhk_exo_step_budget.py [--wearer-kg 50 66 100]
        [--lean-deg 0] [--tip-ahead-m M]

Printed (one JSON line per wearer, 50 / 66 / 100 kg by default; lengths in m, from the stance
ankle; :func:`budget`):

- ``slsp``: the single stance with the trunk upright (ODOM's premise, eq. 15 with theta3
  fixed; ``--lean-deg`` leans the whole body forward about the stance ankle) and the stance
  leg following the stance hip (0 -> -8 deg: the body vaulted over the stance foot): the
  eq.-15 COG (links 1-6) and the swing ankle at the SLSP start / end, and the COG's travel
  against the width of the desired area (30-42 % of the stance foot -> tips line,
  ``tip_ahead_m`` of mechanics/devices/cuhk_exo.yaml for that line);
- ``step_m``: the swing ankle at the SLSP end (the reference's step, hip 15 / knee 15 deg);
- ``dlsp_end``: the published end of the double stance (front hip 0 / knee 0, rear hip -16 deg
  / knee 0) with that step: the trunk pitch it implies with both feet flat (the legs and the
  floor a rigid triangle), and the rear-ankle rise (rear heel off, the foot rolled onto its
  ball) it implies with the trunk upright and the front leg vertical, with the rear-foot load
  below which the ankle spring can hold that heel-off (the spring's moment at the implied
  foot pitch over the ankle -> ball lever).
"""

from __future__ import annotations

import argparse
import json
import math

from controller.odom import OdomParams, offline_reference
from mechanics.cuhk_exo import ARM_MASS_FRACTION, CuhkExoParams
from mechanics.segments import foot_with_plate, with_link
from mechanics.winter import winter_body

AREA = (0.30, 0.42)  # docs/reference.md: SLSP desired area, fraction of stance foot -> tips


def _segments(params: CuhkExoParams) -> dict:
    wb = winter_body(params.wearer_mass_kg, params.wearer_height_m)
    ex = params.exo
    th = with_link(wb.thigh, ex.thigh_kg, ex.thigh_com_fraction)
    sh = with_link(wb.shank, ex.shank_kg, ex.shank_com_fraction)
    ft = foot_with_plate(wb, ex.foot_kg)
    m_hat = wb.hat.mass_kg - 2.0 * ARM_MASS_FRACTION * params.wearer_mass_kg
    m_tr = m_hat + ex.trunk_kg
    c_tr = (m_hat * wb.hat.com_from_proximal_m + ex.trunk_kg * ex.trunk_com_above_hip_m) / m_tr
    fg = wb.foot_geometry
    return {
        "lt": wb.thigh.length_m, "ls": wb.shank.length_m, "ha": -fg.sole_y_m,
        "mt": th.mass_kg, "ct": th.com_from_joint_m, "ms": sh.mass_kg, "cs": sh.com_from_joint_m,
        "mf": ft.mass_kg, "cfx": ft.com_x_m, "m_tr": m_tr, "c_tr": c_tr,
        "ball_x": fg.metatarsal_x_m,
    }  # fmt: skip


def _pose(s: dict, q: list[float], stance: int, lean: float) -> dict:
    """Links 1-6 posed: stance ankle at x = 0, stance knee straight, trunk pitch -lean
    (upright = 0), every angle as odom's (flexion +, thigh = hip + trunk)."""
    swing = 1 - stance
    trunk = -lean
    th_st = q[stance] + trunk  # stance thigh (= shank: knee straight) from the vertical
    sn = math.sin
    knee_st = -s["ls"] * sn(th_st)
    hip = knee_st - s["lt"] * sn(th_st)
    th_sw = q[swing] + trunk
    sh_sw = th_sw - q[2 + swing]
    knee_sw = hip + s["lt"] * sn(th_sw)
    ankle_sw = knee_sw + s["ls"] * sn(sh_sw)
    parts = (
        (s["mf"], s["cfx"]),  # stance foot (flat)
        (s["ms"], -s["cs"] * sn(th_st) + knee_st + s["ls"] * sn(th_st)),  # stance shank
        (s["mt"], hip - s["ct"] * sn(th_st)),  # stance thigh
        (s["m_tr"], hip - s["c_tr"] * sn(trunk)),  # trunk (HAT without the arms + frame)
        (s["mt"], hip + s["ct"] * sn(th_sw)),  # swing thigh
        (s["ms"], knee_sw + s["cs"] * sn(sh_sw)),  # swing shank
        (s["mf"], ankle_sw + s["cfx"]),  # swing foot
    )
    m = sum(p[0] for p in parts)
    return {"cog": sum(p[0] * p[1] for p in parts) / m, "hip": hip, "swing_ankle": ankle_sw}


def budget(wearer_kg: float = 66.0, height_m: float = 1.70, lean_deg: float = 0.0,
           tip_ahead_m: float | None = None, ankle_k: float | None = None) -> dict:  # fmt: skip
    """The figures of the module docstring for one wearer."""
    params = CuhkExoParams.from_yaml(wearer_mass_kg=wearer_kg, wearer_height_m=height_m)
    span = params.crutches.tip_ahead_m if tip_ahead_m is None else tip_ahead_m
    k_ankle = params.joints.ankle_stiffness_Nm_per_rad if ankle_k is None else ankle_k
    s = _segments(params)
    p = OdomParams()
    lean = math.radians(lean_deg)
    # the first half cycle: the left leg (0) swings, the right (1) stands
    t0, t1 = p.swing_start * 2 * p.step_period_s, p.swing_end * 2 * p.step_period_s - 1e-9
    a = _pose(s, offline_reference(p, t0).q, 1, lean)
    b = _pose(s, offline_reference(p, t1).q, 1, lean)
    travel = b["cog"] - a["cog"]
    width = (AREA[1] - AREA[0]) * span
    step = b["swing_ankle"]
    # DLSP end: rear hip -16 deg, front hip 0, knees straight, feet flat `step` apart
    leg = s["lt"] + s["ls"]
    half = math.asin(min(1.0, 0.5 * step / leg))  # each leg's tilt in the isosceles triangle
    trunk_pitch = half  # front thigh at +half with the front hip 0: the trunk pitched back
    rear = -p.rear_hip_rad
    rise = leg * (1.0 - math.cos(rear))  # rear ankle above the front one, trunk upright
    foot_pitch = math.asin(min(1.0, rise / s["ball_x"]))  # rolled onto the ball
    ankle = rear - foot_pitch  # dorsiflexion left at the rear ankle (shank at -16 deg)
    # the spring (from its neutral angle) pushes the heel up with k x dorsiflexion; the rear
    # foot's load, through the ankle, pushes it down with load x (ankle -> ball): heel off
    # below this load
    neutral = math.radians(params.joints.ankle_neutral_deg)
    heel_off_load = k_ankle * max(0.0, ankle - neutral) / s["ball_x"]
    return {
        "wearer_kg": wearer_kg,
        "slsp": {
            "cog_start": round(a["cog"], 3),
            "cog_end": round(b["cog"], 3),
            "cog_travel": round(travel, 3),
            "area_width": round(width, 3),
            "span_for_travel": round(travel / (AREA[1] - AREA[0]), 2),
            "hip_start": round(a["hip"], 3),
            "hip_end": round(b["hip"], 3),
        },
        "step_m": round(step, 3),
        "dlsp_end": {
            "trunk_pitch_back_deg_feet_flat": round(math.degrees(trunk_pitch), 1),
            "rear_ankle_rise_m_trunk_upright": round(rise, 3),
            "rear_foot_pitch_deg": round(math.degrees(foot_pitch), 1),
            "rear_ankle_dorsiflexion_deg": round(math.degrees(ankle), 1),
            "ankle_spring_heel_off_load_N": round(heel_off_load, 1),
        },
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--wearer-kg", type=float, nargs="*", default=[50.0, 66.0, 100.0])
    ap.add_argument("--lean-deg", type=float, default=0.0)
    ap.add_argument("--tip-ahead-m", type=float, default=None)
    a = ap.parse_args()
    for kg in a.wearer_kg:
        print(json.dumps(budget(kg, lean_deg=a.lean_deg, tip_ahead_m=a.tip_ahead_m)))


if __name__ == "__main__":
    main()
