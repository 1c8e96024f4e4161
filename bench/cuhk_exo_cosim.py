"""CUHK-EXO crutch walk in the FULL co-simulation (scenarios/cuhk_exo_walk.yaml) for one
wearer, and the per-step numbers of bench/cuhk_exo_walk.py from its MCAP.

    PYTHONPATH=. .venv/bin/python bench/cuhk_exo_cosim.py [--wearer-kg 50] [--seconds 66]

``--wearer-kg`` overrides the scenario's wearer (height kept; the odom controller's mass
parameters p, r, q follow it: cosim/devices.py cuhk_exo); the scenario file is not changed.
Prints the check verdicts and one JSON line: steps (front
- rear ankle at the end of each 6 s single step), front_x (the front ankle then),
front_advance (per step), peak crutch force, peak |tau_joint| per joint, min COM height,
fall time (COM below 0.6 m or |pitch| > 0.7 rad, as the harness), wall time.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from cosim.master import Master
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario

SCENARIO = PROJECT_ROOT / "scenarios" / "cuhk_exo_walk.yaml"


def run(wearer_kg: float | None, seconds: float | None, result: Path) -> dict:
    sc = load_scenario(SCENARIO)
    upd = {}
    if seconds is not None:
        upd["duration_s"] = seconds
    if wearer_kg is not None and wearer_kg != sc.body.mass_kg:
        upd["wearer"] = sc.body.model_copy(update={"mass_kg": wearer_kg})
    sc = sc.model_copy(update=upd)
    wall = time.perf_counter()
    m = Master(sc, result_path=result)
    res = m.run(progress=False)
    wall = time.perf_counter() - wall
    for v in res.verdicts:
        print(("PASS " if v.ok else "FAIL ") + v.message)
    return {"status": res.status, "error": res.error, "wall_s": round(wall, 1), **summary(result)}


def summary(path: Path, period_s: float = 6.0) -> dict:
    """Per-step numbers from the recorded contact / joints topics."""
    data = read_run(path)
    c, j = data.topics["contact"], data.topics["joints"]
    t = c.t_s
    fl, fr = c.column("foot_x_l"), c.column("foot_x_r")
    pitch, com_y = c.column("trunk_pitch"), c.column("cog_y")
    bad = np.nonzero((np.abs(pitch) > 0.7) | (com_y < 0.6))[0]
    fell = float(t[bad[0]]) if len(bad) else None
    steps, front = [], []
    k = 1
    while k * period_s <= t[-1] + 1e-9 and (fell is None or k * period_s < fell):
        i = min(len(t) - 1, int(np.searchsorted(t, k * period_s - 1e-6)))
        swing = (k - 1) % 2  # odom first_swing 0: the left leg swings in even half cycles
        a = (fl[i], fr[i])
        steps.append(round(float(a[swing] - a[1 - swing]), 4))
        front.append(round(float(max(a)), 4))
        k += 1
    crutch = np.maximum(c.column("crutch_fn_l"), c.column("crutch_fn_r"))
    return {
        "fell_at": fell,
        "steps": steps,
        "steps_forward": sum(1 for s in steps if s > 0.1),
        "front_x": front,
        "front_advance": [round(front[i + 1] - front[i], 4) for i in range(len(front) - 1)],
        "peak_crutch_N": round(float(crutch.max()), 1),
        "peak_tau_joint": {
            f: round(float(np.abs(j.column(f)).max()), 1) for f in j.select("tau_joint")
        },
        "com_min": round(float(com_y.min()), 4),
        "pitch_range_deg": [round(float(np.degrees(x)), 1) for x in (pitch.min(), pitch.max())],
        "front_foot_x_end": round(float(c.column("front_foot_x")[-1]), 4),
        "crutch_swings": int(c.column("crutch_swings")[-1]),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--wearer-kg", type=float, default=None)
    ap.add_argument("--seconds", type=float, default=None)
    ap.add_argument("--result", default=None, help="MCAP path (default results/...)")
    a = ap.parse_args()
    kg = a.wearer_kg
    result = Path(a.result or f"results/cuhk_exo_walk_{int(kg) if kg else 66}kg.mcap")
    print(json.dumps(run(kg, a.seconds, result)))


if __name__ == "__main__":
    main()
