"""CUHK-EXO: the shipped push scenarios with the patient's arm law or odom's parameters
changed, ODOM off and on (issue 21: what the patient does decides what ODOM can do;
docs/cuhk_exo.md).

    PYTHONPATH=. .venv/bin/python bench/cuhk_exo_push_variants.py [--arm KEY=VALUE ...]
        [--ctl KEY=VALUE ...] [--joints KEY=VALUE ...] [--wearer-kg KG] [--seconds 39.5]
        [--workers 2] [--scenarios NAME ...] [--trace T0 T1 DT]

``--arm``: a ``patient_arms`` field of mechanics/devices/cuhk_exo.yaml (e.g.
``trunk_kp_Nm_per_rad=3000 trunk_kd_Nms_per_rad=300``, ``com_kx_N_per_m=3000``), for this
run only; ``--joints``: a ``joints`` field (e.g. ``ankle_stiffness_Nm_per_rad=300
ankle_neutral_deg=4``: the passive ankle's spring); ``--ctl``: an odom parameter (e.g.
``phi_rate_radps=2.5``); ``--wearer-kg``: another wearer (height kept; odom's p, r, q follow).  Runs
scenarios/cuhk_exo_push_pd.yaml and cuhk_exo_push_odom.yaml to ``--seconds`` (39.5 s: both
pushes, the forward one at 25.5 s and the backward one at 37.5 s) and prints per run the
COP recovery after each push (bench/cuhk_exo_push.py ``recovery``: back inside its area for
0.1 s; None = not within the run), the share of time the COP is outside after the 3 s ramp
(None: the run ends before), the front ankle at the end and whether the COM fell below 0.8
m; per 6 s single step the step and the front ankle's advance (bench/cuhk_exo_cosim.py
``summary``: front - rear ankle at the end of each single step, up to a fall: COM below 0.6
m or |pitch| > 0.7 rad); the peak joint torque and crutch force.
``--scenarios``: other scenarios (e.g. ``cuhk_exo_walk`` to 66 s: the undisturbed walk,
``--ctl odom_enable=0`` for PD only).  ``--trace T0 T1 DT``: per run, the state every DT
from T0 to T1 (:func:`trace`: the four sole FSR loads heel / ball left, right, the crutch
tip loads, the ankles, COM, crutch line, trunk pitch, hip / knee / ankle angles, the
controller's support code) -- what the double stance does after a step (docs/cuhk_exo.md,
"Step length").
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

TRACE_HEAD = (
    "t_s heel_l ball_l heel_r ball_r crutch_l crutch_r [N] | ankle_x_l ankle_x_r com_x "
    "crutch_x [m] pitch | hip_l hip_r knee_l knee_r ankle_l ankle_r [deg] | support"
)


def trace(path: Path, t0: float, t1: float, dt: float) -> list[str]:
    """One line per sample time from t0 to t1 (step dt) of the recorded run at ``path``
    (columns: ``TRACE_HEAD``; pitch and angles in deg, back / flexion / dorsiflexion +)."""
    import numpy as np

    from cosim.results import read_run

    r = read_run(path)
    c, j, k = r.topics["contact"], r.topics["joints"], r.topics["controller"]
    loads = ("sole_fn_heel_l", "sole_fn_ball_l", "sole_fn_heel_r", "sole_fn_ball_r",
             "crutch_fn_l", "crutch_fn_r")  # fmt: skip
    xs = ("foot_x_l", "foot_x_r", "cog_x", "crutch_x")
    angles = ("q_hip_l", "q_hip_r", "q_knee_l", "q_knee_r", "q_ankle_l", "q_ankle_r")

    def at(topic, t):
        return min(int(np.searchsorted(topic.t_s, t - 1e-9)), len(topic.t_s) - 1)

    out = [TRACE_HEAD]
    for t in np.arange(t0, t1 + 1e-9, dt):
        i, ij, ik = at(c, t), at(j, t), at(k, t)
        row = [f"{c.t_s[i]:6.2f}"] + [f"{c.column(n)[i]:4.0f}" for n in loads] + ["|"]
        row += [f"{c.column(n)[i]:6.3f}" for n in xs]
        row += [f"{np.degrees(c.column('trunk_pitch')[i]):5.1f}", "|"]
        row += [f"{np.degrees(j.column(n)[ij]):5.1f}" for n in angles]
        row += ["|", str(int(k.column("support")[ik]))]
        out.append(" ".join(row))
    return out


def _run(job: tuple) -> dict:
    name, arm, ctl, joints, wearer_kg, seconds, tr, out_dir = job
    import mechanics.cuhk_exo as ce
    from bench.cuhk_exo_cosim import summary
    from bench.cuhk_exo_push import recovery
    from cosim.master import Master
    from cosim.results import read_run
    from cosim.scenario import PROJECT_ROOT, load_scenario

    original = ce.CuhkExoParams.from_yaml.__func__

    def from_yaml(cls, *a, **kw):
        p = original(cls, *a, **kw)
        return dataclasses.replace(
            p,
            arms=dataclasses.replace(p.arms, **arm),
            joints=dataclasses.replace(p.joints, **joints),
        )

    ce.CuhkExoParams.from_yaml = classmethod(from_yaml)
    sc = load_scenario(PROJECT_ROOT / "scenarios" / f"{name}.yaml")
    params = {**sc.controller.parameters, **ctl}
    ctrl = sc.controller.model_copy(update={"parameters": params})
    sc = sc.model_copy(update={"controller": ctrl, "duration_s": seconds})
    if wearer_kg is not None:  # validated as the file would be (the 50-100 kg range)
        sc = sc.with_settings({"wearer.mass_kg": wearer_kg}, origin="--wearer-kg")
    path = Path(out_dir) / f"{name}.mcap"
    res = Master(sc, result_path=path).run(progress=False)
    r = read_run(path)
    k, c = r.topics["controller"], r.topics["contact"]
    pushes = [e.at_s for e in sc.events if e.action == "push" and e.force_N[0] != 0.0]
    rec = [recovery(k.t_s, k.column("cop_outside"), t0) for t0 in pushes if t0 < seconds]
    steps = summary(path)
    out = k.column("cop_outside")[k.t_s > 3.0]  # after the ramp
    return {
        "scenario": name,
        "wearer_kg": sc.body.mass_kg,
        "status": res.status,
        "recovery_s": [None if x is None else round(x, 2) for x in rec],
        "cop_outside": round(float(out.mean()), 3) if len(out) else None,
        "front_ankle_m": round(float(c.column("front_foot_x")[-1]), 3),
        "fell": bool((c.column("cog_y") < 0.8).any()),
        "fell_at": steps["fell_at"],
        "steps_m": steps["steps"],
        "front_advance_m": steps["front_advance"],
        "peak_tau_joint_Nm": max(steps["peak_tau_joint"].values()),
        "peak_crutch_N": steps["peak_crutch_N"],
        "trace": trace(path, *tr) if tr else None,
    }


def _pairs(items: list[str]) -> dict[str, float]:
    out = {}
    for s in items:
        key, _, value = s.partition("=")
        out[key] = float(value)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--arm", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--ctl", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--joints", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--wearer-kg", type=float, default=None)
    ap.add_argument("--trace", type=float, nargs=3, default=None, metavar=("T0", "T1", "DT"))
    ap.add_argument("--seconds", type=float, default=39.5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scenarios", nargs="*", default=["cuhk_exo_push_pd", "cuhk_exo_push_odom"])
    a = ap.parse_args()
    arm, ctl, joints = _pairs(a.arm), _pairs(a.ctl), _pairs(a.joints)
    out = tempfile.mkdtemp(prefix="cuhk_push_variants_")
    jobs = [(n, arm, ctl, joints, a.wearer_kg, a.seconds, a.trace, out) for n in a.scenarios]
    with ProcessPoolExecutor(a.workers) as ex:
        for row in ex.map(_run, jobs):
            lines = row.pop("trace")
            print(json.dumps({"arm": arm, "ctl": ctl, "joints": joints, **row}))
            for line in lines or ():
                print(line)


if __name__ == "__main__":
    main()
