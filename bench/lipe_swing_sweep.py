"""Which LIPE swings fit the motor's envelope at the cutoff voltage and still walk?

    .venv/bin/python bench/lipe_swing_sweep.py [--seconds 25] [--workers 2] [--after 6]
        [--gait A_DEG SWING_S] CASE ...

Runs scenarios/lipe_treadmill_quick.yaml once per CASE and prints, per case, the motor
envelope at the cutoff voltage (bench/lipe_motor_envelope.py: share of samples outside per
hip, the worst point's speed and torque at the motor, its voltage margin) and the five walk
checks plus the load-side torque peak (docs/decisions.md, "What walks means on the LIPE rig";
the same checks bench/lipe_walk_robustness.py reports).  A CASE is ``NAME;KEY=VALUE;...``
with dotted scenario keys as for ``exocosim run --set`` (e.g.
``peak.6;controller.parameters.swing_peak_fraction=0.6``).  ``--gait A_DEG SWING_S`` adds
to every case the cadence and stance fraction of a step of amplitude A on the belt (the
stance time 2 L sin A / v, L = 0.8 m) and a swing of SWING_S seconds (the rig's gait in those
two quantities, docs/decisions.md, "The rig's gait"); a case's own keys win.  Exploration
only: nothing here is shipped or tuned (issue 20; results in docs/notes/decisions-log.md,
"A swing inside the motor envelope").
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import math
import multiprocessing
import sys
import tempfile
from pathlib import Path

from lipe_walk_robustness import COLUMNS, WALK  # bench/ (scripts run from bench/)

from cosim.scenario import load_scenario
from exocore.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "lipe_treadmill_quick.yaml"


def gait_of(a_deg: float, swing_s: float, speed_mps: float = 0.6, leg_m: float = 0.8) -> dict:
    """Cadence and stance fraction of a step of amplitude A (deg) and a swing of swing_s."""
    stance_s = 2.0 * leg_m * math.sin(math.radians(a_deg)) / speed_mps
    period = stance_s + swing_s
    return {"gait.cadence_spm": 120.0 / period, "gait.stance_fraction": stance_s / period}


def run_case(job: tuple[str, dict, list[str], float, float]) -> tuple[str, dict]:
    """One run in a fresh process: (name, {"envelope": ..., "checks": ..., "status": ...})."""
    name, base, pairs, seconds, after_s = job
    sys.path.insert(0, str(ROOT / "bench"))
    from lipe_motor_envelope import envelope

    from cosim.master import run_scenario
    from cosim.scenario import load_scenario

    # the case's own KEY=VALUE settings after the --gait ones: they win
    sc = load_scenario(SCENARIO).with_settings({"duration_s": seconds, **base})
    sc = sc.with_settings(pairs)
    out = Path(tempfile.mkdtemp(prefix="exocosim_swing_")) / "run.mcap"
    result = run_scenario(sc, out, progress=False)
    got = {v.name: (float(v.value), bool(v.passed)) for v in result.verdicts}
    return name, {
        "status": result.status,
        "envelope": envelope(out, after_s),
        "checks": {c: got.get(c, (math.nan, False)) for c, _, _ in COLUMNS},
        "path": str(out),
    }


def row(name: str, res: dict) -> str:
    env = res["envelope"]
    cells = [name]
    for joint in ("hip_l", "hip_r"):
        j = env["joints"][joint]
        cells.append(f"{100 * j['outside_share']:.2f}")
    worst = min(env["joints"].values(), key=lambda j: j["worst_voltage_margin_V"])
    cells += [
        f"{worst['worst_omega_rad_s']:.0f}",
        f"{worst['worst_torque_Nm']:.3f}",
        f"{worst['worst_voltage_margin_V']:+.2f}",
    ]
    for check, _, scale in COLUMNS:
        value, passed = res["checks"][check]
        cells.append(f"{value * scale:.3g}" + ("" if passed else " x"))
    walks = res["status"] == "completed" and all(res["checks"][c][1] for c in WALK)
    cells.append("yes" if walks else "no")
    return "| " + " | ".join(cells) + " |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="+", help="NAME;KEY=VALUE;...")
    ap.add_argument("--seconds", type=float, default=25.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--after", type=float, default=6.0, help="envelope from S s on")
    ap.add_argument("--gait", nargs=2, type=float, metavar=("A_DEG", "SWING_S"))
    args = ap.parse_args()
    base = gait_of(*args.gait) if args.gait else {}
    sc = load_scenario(SCENARIO)
    jobs = []
    for text in args.cases:
        name, *pairs = text.split(";")
        try:  # a bad case is named before any run starts
            sc.with_settings(pairs, origin=f"case {name!r}:")
        except ConfigError as err:
            print(f"lipe_swing_sweep: {err}", file=sys.stderr)
            raise SystemExit(2) from None
        jobs.append((name, base, pairs, args.seconds, args.after))
    head = ["case", "outside L [%]", "outside R [%]", "worst [rad/s]", "at [N m]", "margin [V]"]
    head += [label for _, label, _ in COLUMNS] + ["walks"]
    print("| " + " | ".join(head) + " |")
    print("|---|" + "---:|" * (len(head) - 2) + "---|")
    ctx = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(args.workers, mp_context=ctx, max_tasks_per_child=1) as pool:
        for name, res in pool.map(run_case, jobs):
            print(row(name, res), flush=True)
    print(
        f"\n{args.seconds:g} s each, envelope after {args.after:g} s; x = the check's limit "
        "is missed; walks = the five walk checks met"
    )


if __name__ == "__main__":
    main()
