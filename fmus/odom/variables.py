# ruff: noqa: E501  (one row per variable: the table reads better unwrapped)
"""The variables of the odom FMU, one table for both model descriptions.

``python fmus/odom/variables.py`` writes modelDescription.xml (FMI 2.0) and
modelDescription_fmi3.xml (FMI 3.0) next to this file; the C table in odom_vars.c must list
the same value references (tests/controller/test_odom_fmu.py reads every start value back
through both FMUs).  Start values are Python reprs of the doubles odm_default_params sets,
so they round-trip exactly.  Float64 value references are the same in FMI 2 and FMI 3; the
Int32 variables have their own FMI 3 value references (fmus/common/fmu_model.h).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

DEG = math.pi / 180.0
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tools"))
from model_description import ControllerFmu, Var  # noqa: E402  (fmus/tools/)

GUID = "{6f0b7f5e-2a8c-4d39-9a51-0d7c3e1b9a21}"
TOKEN = "{b3c1e8d2-7f45-4e0a-8c6b-5a9d2f1e4c73}"
JOINTS = ("left hip", "right hip", "left knee", "right knee")
LEGS = ("left", "right")

V: list[Var] = []


def var(name, vr, caus, var_, typ="Real", unit=None, start=None, lo=None, hi=None, desc="",
        vr3=None):  # fmt: skip
    V.append(Var(name, vr, caus, var_, typ, unit, start, lo, hi, desc, vr3))


for i, j in enumerate(JOINTS):
    var(f"q[{i}]", i, "input", "continuous", unit="rad", start=0.0,
        desc=f"{j} angle, flexion positive, 0 = upright")  # fmt: skip
for i, j in enumerate(JOINTS):
    var(f"qd[{i}]", 4 + i, "input", "continuous", unit="rad/s", start=0.0, desc=f"{j} velocity")
for i, j in enumerate(JOINTS):
    var(f"tau_meas[{i}]", 8 + i, "input", "continuous", unit="N*m", start=0.0,
        desc=f"{j} torque sensor (not used by this law)")  # fmt: skip
for i, leg in enumerate(LEGS):
    var(f"foot_x[{i}]", 12 + i, "input", "continuous", unit="m", start=0.0,
        desc=f"{leg} ankle centre, forward position in the ground frame")  # fmt: skip
var("crutch_x", 14, "input", "continuous", unit="m", start=0.3,
    desc="crutch tips (mean of both), forward position")  # fmt: skip
var("cop_x", 15, "input", "continuous", unit="m", start=0.0,
    desc="system centre of pressure (feet + crutches), forward position")  # fmt: skip
var("mode", 0, "input", "discrete", typ="Integer", start=1, lo=0, hi=1, vr3=16,
    desc="0 = stand upright, 1 = walk (gait clock and ramp restart when entered)")  # fmt: skip

for i, j in enumerate(JOINTS):
    var(f"tau_cmd[{i}]", 20 + i, "output", "continuous", unit="N*m",
        desc=f"{j} torque setpoint for [t, t+h), flexion positive")  # fmt: skip
for i, j in enumerate(JOINTS):
    var(f"q_ref[{i}]", 24 + i, "output", "continuous", unit="rad",
        desc=f"{j} reference incl. the ODOM modification")  # fmt: skip
for i, j in enumerate(JOINTS):
    var(f"qd_ref[{i}]", 28 + i, "output", "continuous", unit="rad/s", desc=f"{j} reference rate")
var("phase", 32, "output", "continuous", desc="gait-cycle phase in [0, 1); 0 standing")
var("support", 33, "output", "discrete",
    desc="0 = double-leg stance, 1 = single-leg stance left, 2 = single-leg stance right")  # fmt: skip
var("cop_fraction", 34, "output", "discrete",
    desc="COP along the support line at the last ODOM update")  # fmt: skip
var("cop_error_m", 35, "output", "discrete", unit="m",
    desc="required COP shift (bound - fraction) x line length at the last update; 0 inside")  # fmt: skip
for i, leg in enumerate(LEGS):
    var(f"phi_target[{i}]", 36 + i, "output", "discrete", unit="rad",
        desc=f"{leg} hip modification target of the last update")  # fmt: skip
for i, leg in enumerate(LEGS):
    var(f"phi[{i}]", 38 + i, "output", "continuous", unit="rad",
        desc=f"{leg} hip modification applied (rate limited)")  # fmt: skip
var("odom_saturated", 40, "output", "discrete",
    desc="1 if the last update clamped the asin argument or phi_max_rad")  # fmt: skip
var("cop_outside", 41, "output", "discrete",
    desc="1 if the COP was outside the desired area at the last update (also with odom_enable 0), else 0; 0 standing and in the ramp")  # fmt: skip

REF = "docs/reference.md, CUHK-EXO"
P = [
    ("step_period_s", "fixed", "s", 6.0, 0.0, None, f"single-step period ({REF})"),
    ("swing_start", "fixed", None, 0.01, 0.0, 0.5, f"knee flexion stage starts, fraction of the gait cycle ({REF})"),
    ("knee_flex_end", "fixed", None, 0.125, 0.0, 0.5, f"knee flexion stage ends: swing peak ({REF})"),
    ("swing_end", "fixed", None, 0.25, 0.0, 0.5, f"knee extension stage ends, DLSP starts ({REF})"),
    ("swing_hip_peak_rad", "fixed", "rad", 38.0 * DEG, None, None, f"swing hip peak 38 deg ({REF})"),
    ("swing_knee_peak_rad", "fixed", "rad", 89.0 * DEG, None, None, f"swing knee peak 89 deg ({REF})"),
    ("swing_end_hip_rad", "fixed", "rad", 15.0 * DEG, None, None, f"hip at the end of knee extension 15 deg ({REF})"),
    ("swing_end_knee_rad", "fixed", "rad", 15.0 * DEG, None, None, f"knee at the end of knee extension 15 deg ({REF})"),
    ("rear_hip_rad", "fixed", "rad", -16.0 * DEG, None, None, f"rear hip at the end of DLSP -16 deg ({REF})"),
    ("ramp_s", "fixed", "s", 3.0, 0.0, None, "walk start: blend from upright into the gait (estimate)"),
    ("odom_period_s", "fixed", "s", 0.02, 0.0, None, f"ODOM update period, 50 Hz ({REF})"),
    ("k1", "tunable", None, 0.85, 0.0, None, f"dx_COG / dx_COP in SLSP ({REF})"),
    ("k2", "tunable", None, 0.45, 0.0, None, f"dx_COG / dx_COP in DLSP ({REF})"),
    ("slsp_area_low", "tunable", None, 0.30, 0.0, 1.0, f"desired COP area in SLSP, stance foot -> crutch tips ({REF})"),
    ("slsp_area_high", "tunable", None, 0.42, 0.0, 1.0, f"({REF})"),
    ("dlsp_area_low", "tunable", None, 0.30, 0.0, 1.0, "desired COP area in DLSP, front foot -> crutch tips (docs/reference.md: defined as the SLSP area)"),
    ("dlsp_area_high", "tunable", None, 0.42, 0.0, 1.0, "(same source)"),
    ("p_kgm", "tunable", "kg*m", -29.02, None, None, "p = -m2 d2 - (m3+m4+m5+m6) l2 (mechanics/cuhk_exo.py eight_link_mass_parameters, 90 kg system)"),
    ("r_kgm", "tunable", "kg*m", 4.696, None, None, "r = m5 d5 + m6 l5 (same source)"),
    ("q_kg", "tunable", "kg", 83.4, 0.0, None, "q = sum of the masses of links 1-6, arm + crutch links excluded (eq. 15; same source)"),
    ("phi_max_rad", "tunable", "rad", 0.2, 0.0, None, "|hip modification| limit (estimate)"),
    ("phi_rate_radps", "tunable", "rad/s", 0.5, 0.0, None, "hip modification rate limit (estimate)"),
    ("kp_hip", "tunable", "N*m/rad", 600.0, 0.0, None, "hip PD proportional gain (estimate)"),
    ("kd_hip", "tunable", "N*m*s/rad", 40.0, 0.0, None, "hip PD derivative gain (estimate)"),
    ("kp_knee", "tunable", "N*m/rad", 400.0, 0.0, None, "knee PD proportional gain (estimate)"),
    ("kd_knee", "tunable", "N*m*s/rad", 25.0, 0.0, None, "knee PD derivative gain (estimate)"),
    ("tau_max_hip", "tunable", "N*m", 100.0, 0.0, None, "hip torque command limit (estimate)"),
    ("tau_max_knee", "tunable", "N*m", 100.0, 0.0, None, "knee torque command limit (estimate)"),
]  # fmt: skip
for k, (name, vb, unit, start, lo, hi, desc) in enumerate(P):
    var(name, 100 + k, "parameter", vb, unit=unit, start=start, lo=lo, hi=hi, desc=desc)
var("n_joints", 1, "parameter", "fixed", typ="Integer", start=4, lo=4, hi=4, vr3=200,
    desc="powered joints (fixed: hips and knees)")  # fmt: skip
var("first_swing", 2, "parameter", "fixed", typ="Integer", start=0, lo=0, hi=1, vr3=201,
    desc="0 = the left leg swings first, 1 = the right")  # fmt: skip
var("odom_enable", 3, "parameter", "tunable", typ="Integer", start=1, lo=0, hi=1, vr3=202,
    desc="1 = online modification on, 0 = offline trajectories only (the COP monitor still runs)")  # fmt: skip

UNITS = {
    "rad": 'rad="1"', "rad/s": 's="-1" rad="1"', "N*m": 'kg="1" m="2" s="-2"', "m": 'm="1"',
    "s": 's="1"', "kg": 'kg="1"', "kg*m": 'kg="1" m="1"',
    "N*m/rad": 'kg="1" m="2" s="-2" rad="-1"', "N*m*s/rad": 'kg="1" m="2" s="-1" rad="-1"',
}  # fmt: skip
DESCRIPTION = (
    "CUHK-EXO crutch gait (docs/reference.md): offline joint trajectories from the published key "
    "angles, online hip modification from the system COP (ODOM, k1 = 0.85 SLSP, k2 = 0.45 "
    "DLSP, 50 Hz), PD joint control; joints 0 = left hip, 1 = right hip, 2 = left knee, "
    "3 = right knee.  Equations: controller/odom.py.  doStep(t, h) evaluates at t with the "
    "inputs set before the call; tau_cmd is the setpoint for [t, t+h)."
)


FMU = ControllerFmu(
    name="odom",
    guid=GUID,
    token=TOKEN,
    description=DESCRIPTION,
    variables=tuple(V),
    sources=("odom_vars.c", "odom_core.c"),
    units=UNITS,
    libm="libm (floor, fmod, sin, cos, asin, atan2, sqrt, pow)",
)


def generated() -> dict[str, str]:
    """File name -> text of the generated model and build descriptions."""
    return FMU.generated()


if __name__ == "__main__":
    FMU.write(HERE)
