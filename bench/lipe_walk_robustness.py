"""Does the LIPE quick walk still walk when the rig, the gear and the controller vary?

    .venv/bin/python bench/lipe_walk_robustness.py [--workers 2] [--seconds 60] [--only NAME ...]
                                                  [--set KEY=VALUE ...] [--write]

Runs scenarios/lipe_treadmill_quick.yaml once as shipped and once per case, one change at a
time (issue 20): the hip PD gains kp and kd each x0.8 / x1.2; the dummy at 63 / 77 kg (70 kg
+-10 %) and at the rig's 50 / 100 kg ends (docs/reference.md); the gear's friction x0.8 /
x1.2 (the harmonic drive's no-load running torque, starting torque and output friction
together, electrical/parts/hd_size20_160.yaml; the mesh efficiency is re-derived from the
catalogue efficiency at rated torque, electrical/harmonic_drive_params.py); the belt at 0.5 /
0.7 m/s (gait.speed_mps: belt and controller together) with the gait the rig's rule gives
for that speed (:func:`gait_for_belt`: the step and the swing time stay, cadence and stance
fraction follow; docs/decisions.md, "The rig's gait: a step, a swing time, a belt"). One row per
case with the walk metrics -- the checks of the scenario, whatever their severity: stance
knee locked angle, stance foot slip, pelvis guide margin, hip tracking RMS per cycle, and
the load-side hip torque peak -- and whether every one of them met its limit; then the same
checks from ``STEADY_S`` on (the start-up left out: does the periodic gait walk?). ``--write``
puts the table into docs/lipe_walk_robustness.md. Nothing here is tuned: a row that misses a
limit is a result. ``--set`` changes the base scenario for every case (dotted keys as for
``exocosim run --set``; not with ``--write``: the table documents the shipped scenario).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import multiprocessing
import tempfile
import time
from pathlib import Path

from doc_section import write_section  # bench/doc_section.py (scripts run from bench/)

from cosim.scenario import PROJECT_ROOT, load_scenario

SCENARIO = PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml"
DOC = PROJECT_ROOT / "docs" / "lipe_walk_robustness.md"
BEGIN, END = "<!-- table: bench/lipe_walk_robustness.py --write -->", "<!-- end of table -->"
GEAR_FRICTION = ("no_load_torque_ref_Nm", "starting_torque_input_Nm", "output_friction_Nm")
# (case name, scenario settings, gear friction factor)
CASES: list[tuple[str, dict, float]] = [
    ("nominal", {}, 1.0),
    ("kp x0.8", {"controller.parameters.kp": 0.8}, 1.0),
    ("kp x1.2", {"controller.parameters.kp": 1.2}, 1.0),
    ("kd x0.8", {"controller.parameters.kd": 0.8}, 1.0),
    ("kd x1.2", {"controller.parameters.kd": 1.2}, 1.0),
    ("dummy 63 kg", {"dummy.mass_kg": 63.0}, 1.0),
    ("dummy 77 kg", {"dummy.mass_kg": 77.0}, 1.0),
    ("dummy 50 kg", {"dummy.mass_kg": 50.0}, 1.0),
    ("dummy 100 kg", {"dummy.mass_kg": 100.0}, 1.0),
    ("gear friction x0.8", {}, 0.8),
    ("gear friction x1.2", {}, 1.2),
    ("belt 0.5 m/s", {"gait.speed_mps": 0.5}, 1.0),
    ("belt 0.7 m/s", {"gait.speed_mps": 0.7}, 1.0),
]
BELT = "gait.speed_mps"
# the walk checks of the scenario (docs/decisions.md, "What walks means on the LIPE rig") and
# the torque check, with the unit each is shown in
COLUMNS = (
    ("walk_stance_knee_locked", "knee locked [deg]", 57.29578),
    ("walk_knees_lock_in_stance", "knee locked share", 1.0),
    ("walk_foot_slip_per_step", "slip [m]", 1.0),
    ("walk_guide_off_its_stops", "guide margin [mm]", 1000.0),
    ("walk_hip_tracking_rms", "tracking RMS [deg]", 57.29578),
    ("hip_torque_repeated_peak", "hip torque [N m]", 1.0),
)
# walking: these checks, not the torque (docs/decisions.md, "The shipped gait slams the knee")
WALK = tuple(name for name, _, _ in COLUMNS if name.startswith("walk_"))
STEADY_S = 10.0  # the start-up (3 s ramp) and the first cycles after it are over
# controller gains are given as factors of the scenario's values
GAINS = ("controller.parameters.kp", "controller.parameters.kd")


def gait_for_belt(gait, speed_mps: float) -> dict[str, float]:
    """The rig's gait at another belt speed: the stance keeps its step on the belt
    (v beta T: the amplitude the guide and the knee release bound) and the swing its
    duration ((1 - beta) T: the shank's pendulum swing that unlocks and relocks the knee),
    so T = step / v + swing time; cadence = 120 / T, beta = (step / v) / T."""
    period = 120.0 / gait.cadence_spm
    step_m = gait.speed_mps * gait.stance_fraction * period
    swing_s = (1.0 - gait.stance_fraction) * period
    stance_s = step_m / speed_mps
    period = stance_s + swing_s
    return {"gait.cadence_spm": 120.0 / period, "gait.stance_fraction": stance_s / period}


def run_case(case: tuple[str, dict, float, float, tuple]) -> tuple[str, dict, bool, str]:
    """One run in a fresh process; returns (name, {check: (value, passed)}, all met, status)."""
    name, settings, friction, seconds, base = case
    from cosim.master import run_scenario
    from electrical import system_params

    sc = load_scenario(SCENARIO).with_settings(list(base))
    params = sc.controller.parameters
    settings = {
        k: (v * float(params[k.rsplit(".", 1)[1]]) if k in GAINS else v)
        for k, v in settings.items()
    }
    if BELT in settings:
        settings |= gait_for_belt(sc.gait, settings[BELT])
    sc = sc.with_settings({"duration_s": seconds, **settings})
    walk_checks = [c for c in sc.checks if c.name in dict((n, 0) for n, _, _ in COLUMNS)]
    steady = [c.model_copy(update={"name": c.name + "@steady", "after_s": STEADY_S})
              for c in walk_checks]  # fmt: skip
    sc = sc.model_copy(update={"checks": [*sc.checks, *steady]})
    cls = system_params.ElectricalParams
    loader = cls.__dict__["from_yaml"]
    if friction != 1.0:
        orig = loader.__func__

        def from_yaml(c, *a, **k):
            ep = orig(c, *a, **k)
            acts = []
            for act in ep.actuators:
                hd = act.harmonic_drive
                hd = dataclasses.replace(
                    hd, **{f: getattr(hd, f) * friction for f in GEAR_FRICTION}
                )
                acts.append(dataclasses.replace(act, harmonic_drive=hd))
            return dataclasses.replace(ep, actuators=tuple(acts))

        cls.from_yaml = classmethod(from_yaml)
    out = Path(tempfile.mkdtemp(prefix="exocosim_walk_")) / "run.mcap"
    try:
        result = run_scenario(sc, out, progress=False)
    finally:
        cls.from_yaml = loader
    got = {v.name: (v.value, v.passed) for v in result.verdicts}
    walk = {c: got.get(c, (float("nan"), False)) for c, _, _ in COLUMNS}
    walk |= {c + "@steady": got.get(c + "@steady", (float("nan"), False)) for c, _, _ in COLUMNS}
    met = result.status == "completed" and all(walk[c][1] and walk[c + "@steady"][1] for c in WALK)
    return name, walk, met, result.status


def table(rows: list[tuple[str, dict, bool, str]], seconds: float) -> str:
    labels = [label for _, label, _ in COLUMNS]
    labels += [f"{label.split(' [')[0]} after {STEADY_S:g} s" for label in labels]
    head = "| case | " + " | ".join(labels) + " | walks |"
    lines = [head, "|---|" + "---:|" * len(labels) + "---|"]
    for name, walk, met, status in rows:
        cells = []
        for suffix in ("", "@steady"):
            for check, _, scale in COLUMNS:
                value, passed = walk[check + suffix]
                cells.append(f"{value * scale:.3g}" + ("" if passed else " **x**"))
        verdict = "yes" if met else ("no" if status == "completed" else status)
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {verdict} |")
    limits = (
        "knee <= 5 deg, locked share >= 0.3, slip <= 0.02 m, margin >= 0, RMS <= 5 deg, "
        "torque <= 120 N m"
    )
    lines += [
        "",
        f"{seconds:g} s each; **x** = the limit is missed ({limits}); the second group: the "
        f"same checks from {STEADY_S:g} s on (units as in the first); walks = the run "
        "completed with every walk check passed, in both groups (the torque is not one).",
    ]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--only", nargs="*", help="case names (default: all)")
    ap.add_argument("--set", nargs="*", default=[], help="KEY=VALUE for every case")
    ap.add_argument("--write", action="store_true", help=f"update {DOC.name}")
    args = ap.parse_args()
    if args.set and args.write:
        ap.error("--write documents the shipped scenario: no --set with it")
    base = tuple(args.set)
    cases = [(n, s, f, args.seconds, base) for n, s, f in CASES if not args.only or n in args.only]
    print(f"{len(cases)} runs of {args.seconds:g} s, {args.workers} workers ...")
    t0 = time.perf_counter()
    ctx = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(args.workers, mp_context=ctx, max_tasks_per_child=1) as pool:
        rows = list(pool.map(run_case, cases))
    text = table(rows, args.seconds)
    print(text)
    print(f"({time.perf_counter() - t0:.0f} s wall)")
    if args.write:
        write_section(DOC, BEGIN, END, text)


if __name__ == "__main__":
    main()
