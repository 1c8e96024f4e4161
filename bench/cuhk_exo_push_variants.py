"""CUHK-EXO: the shipped push scenarios with the patient's arm law or odom's parameters
changed, ODOM off and on (issue 21: what the patient does decides what ODOM can do;
docs/cuhk_exo.md).

    PYTHONPATH=. .venv/bin/python bench/cuhk_exo_push_variants.py [--arm KEY=VALUE ...]
        [--ctl KEY=VALUE ...] [--seconds 39.5] [--workers 2] [--scenarios NAME ...]

``--arm``: a ``patient_arms`` field of mechanics/devices/cuhk_exo.yaml (e.g.
``trunk_kp_Nm_per_rad=3000 trunk_kd_Nms_per_rad=300``, ``com_kx_N_per_m=3000``), for this
run only; ``--ctl``: an odom parameter (e.g. ``phi_rate_radps=2.5``).  Runs
scenarios/cuhk_exo_push_pd.yaml and cuhk_exo_push_odom.yaml to ``--seconds`` (39.5 s: both
pushes, the forward one at 25.5 s and the backward one at 37.5 s) and prints per run the
COP recovery after each push (bench/cuhk_exo_push.py ``recovery``: back inside its area for
0.1 s; None = not within the run), the share of time the COP is outside after the 3 s ramp,
the front ankle at the end and whether the COM fell below 0.8 m; per 6 s single step the
step and the front ankle's advance (bench/cuhk_exo_cosim.py ``summary``: front - rear ankle
at the end of each single step, up to a fall: COM below 0.6 m or |pitch| > 0.7 rad).
``--scenarios``: other scenarios (e.g. ``cuhk_exo_walk`` to 66 s: the undisturbed walk,
``--ctl odom_enable=0`` for PD only).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


def _run(job: tuple) -> dict:
    name, arm, ctl, seconds, out_dir = job
    import mechanics.cuhk_exo as ce
    from bench.cuhk_exo_cosim import summary
    from bench.cuhk_exo_push import recovery
    from cosim.master import Master
    from cosim.results import read_run
    from cosim.scenario import PROJECT_ROOT, load_scenario

    original = ce.CuhkExoParams.from_yaml.__func__

    def from_yaml(cls, *a, **kw):
        p = original(cls, *a, **kw)
        return dataclasses.replace(p, arms=dataclasses.replace(p.arms, **arm)) if arm else p

    ce.CuhkExoParams.from_yaml = classmethod(from_yaml)
    sc = load_scenario(PROJECT_ROOT / "scenarios" / f"{name}.yaml")
    params = {**sc.controller.parameters, **ctl}
    ctrl = sc.controller.model_copy(update={"parameters": params})
    sc = sc.model_copy(update={"controller": ctrl, "duration_s": seconds})
    path = Path(out_dir) / f"{name}.mcap"
    res = Master(sc, result_path=path).run(progress=False)
    r = read_run(path)
    k, c = r.topics["controller"], r.topics["contact"]
    pushes = [e.at_s for e in sc.events if e.action == "push" and e.force_N[0] != 0.0]
    rec = [recovery(k.t_s, k.column("cop_outside"), t0) for t0 in pushes if t0 < seconds]
    steps = summary(path)
    return {
        "scenario": name,
        "status": res.status,
        "recovery_s": [None if x is None else round(x, 2) for x in rec],
        "cop_outside": round(float(k.column("cop_outside")[k.t_s > 3.0].mean()), 3),
        "front_ankle_m": round(float(c.column("front_foot_x")[-1]), 3),
        "fell": bool((c.column("cog_y") < 0.8).any()),
        "fell_at": steps["fell_at"],
        "steps_m": steps["steps"],
        "front_advance_m": steps["front_advance"],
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
    ap.add_argument("--seconds", type=float, default=39.5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scenarios", nargs="*", default=["cuhk_exo_push_pd", "cuhk_exo_push_odom"])
    a = ap.parse_args()
    arm, ctl = _pairs(a.arm), _pairs(a.ctl)
    out = tempfile.mkdtemp(prefix="cuhk_push_variants_")
    jobs = [(n, arm, ctl, a.seconds, out) for n in a.scenarios]
    with ProcessPoolExecutor(a.workers) as ex:
        for row in ex.map(_run, jobs):
            print(json.dumps({"arm": arm, "ctl": ctl, **row}))


if __name__ == "__main__":
    main()
