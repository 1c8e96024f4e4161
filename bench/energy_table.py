"""The LIPE energy table: where the battery's energy goes, each sink with its provenance.

    .venv/bin/python bench/energy_table.py [--scenario FILE] [--duration S] [--set KEY=VALUE]
        [--write]

Runs the scenario (default: the 60 s quick walk), takes each energy sink's integral
(electrical/system.py ``SINKS``) over the walk after the start-up ramp, and prints a table
of mean power and share with the model and part-file values behind each sink, then the hip
work split by support (single stance, double stance, swing; positive and negative mean
power of tau_joint * qd, a foot loaded above cosim/cycle_metrics.py ``LOADED_N``).
``--set dummy.mass_kg=77`` runs with a scenario setting changed (`Scenario.with_settings`).
``--write`` puts both into docs/lipe_energy.md between its markers (the rest of that file is
kept).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
from doc_section import write_section  # bench/doc_section.py (scripts run from bench/)

from cosim.cycle_metrics import LOADED_N
from cosim.master import run_scenario
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario
from electrical.system import SINKS
from exocore.errors import ConfigError

SCENARIO = PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml"
DOC = PROJECT_ROOT / "docs" / "lipe_energy.md"
BEGIN, END = "<!-- energy table: bench/energy_table.py --write -->", "<!-- end of table -->"

PROVENANCE = {
    "loss_batt": "pack R0 + two RC pairs (lipo_7s_10ah.yaml: R0 20-40 mohm, estimates)",
    "baseline": "electronics other than the drives (lipe_electrical.yaml)",
    "loss_drive": "power stage conduction + switching, drive standby (lipe_hip_drive.yaml)",
    "loss_chopper": "regeneration the pack cannot take (brake chopper)",
    "loss_copper": "winding R i^2 at its temperature (EC 90 flat catalogue)",
    "loss_motor_friction": "motor no-load loss, 38 mNm at 3190 rpm (EC 90 flat catalogue)",
    "loss_gear": "gear no-load torque T_NL(n, T), mesh loss, output seals (hd_size20_160.yaml)",
    "compliance": "flexspline and rotor storage (compliant gears only)",
    "mech_joint": "work into the mechanics (legs and rotors; dissipated in contact, knees)",
}


def table(run, t_from_s: float) -> str:
    """The sinks' table of a read run (`cosim.results.read_run`) after ``t_from_s``."""
    b = run.topics["battery"]
    t = b.t_s
    k0 = int(np.searchsorted(t, t_from_s))
    dt = t[-1] - t[k0]
    e_batt = b.column("e_batt_J")[-1] - b.column("e_batt_J")[k0]
    rows = [
        "| sink | mean power [W] | share | from |",
        "|---|---:|---:|---|",
    ]
    for k in SINKS:
        e = b.column(f"e_{k}_J")
        p = (e[-1] - e[k0]) / dt
        rows.append(f"| {k} | {p:.2f} | {100.0 * p * dt / e_batt:.1f} % | {PROVENANCE[k]} |")
    rows.append(f"| **battery (chemical)** | **{e_batt / dt:.2f}** | 100 % | |")
    m = run.topics["motors"]
    t_gear = max(m.column(f)[-1] for f in m.select("t_gear_degC"))
    sc = run.metadata.get("scenario", {}).get("name", run.path.stem)
    return "\n".join(
        [
            f"Scenario `{sc}`, {t[k0]:.0f}-{t[-1]:.0f} s (after the start-up ramp); gear "
            f"temperature at the end {t_gear:.1f} C.",
            "",
            *rows,
        ]
    )


def hip_power(run, t_from_s: float, t_to_s: float = float("inf")) -> tuple[dict, float]:
    """Per hip, the mean positive and negative power of tau_joint * qd [W] over the recorded
    samples in [t_from_s, t_to_s] by support ("single", "double", "swing": they partition the
    samples), and the double-stance share of the samples.  Means over samples, not over the
    time span: an accelerated run's jumps have no samples."""
    j, c = run.topics["joints"], run.topics["contact"]
    t = j.t_s
    sel = (t >= t_from_s) & (t <= t_to_s)
    n = int(sel.sum())
    if n == 0:
        raise ValueError(f"no recorded sample in [{t_from_s}, {t_to_s}] s (run: {t[0]}-{t[-1]} s)")
    loaded = {s: c.column(f"foot_fn_{s}")[sel] > LOADED_N for s in ("l", "r")}
    both = loaded["l"] & loaded["r"]
    out = {}
    for s in ("l", "r"):
        p = (j.column(f"tau_joint_hip_{s}") * j.column(f"qd_hip_{s}"))[sel]
        masks = {"single": loaded[s] & ~both, "double": both, "swing": ~loaded[s]}
        out[s] = {
            k: (p[m & (p > 0.0)].sum() / n, p[m & (p < 0.0)].sum() / n) for k, m in masks.items()
        }
    return out, float(both.mean())


def hip_work(run, t_from_s: float) -> str:
    """`hip_power` as a table."""
    power, double = hip_power(run, t_from_s)
    rows = [
        "| hip | single stance + / - [W] | double stance + / - [W] | swing + / - [W] | net [W] |",
        "|---|---:|---:|---:|---:|",
    ]
    for s, parts in power.items():
        cells = [f"+{pos:.2f} / {neg:.2f}" for pos, neg in parts.values()]
        net = sum(pos + neg for pos, neg in parts.values())
        rows.append(f"| {s} | {' | '.join(cells)} | {net:+.2f} |")
    return "\n".join(
        [f"Hip work by support (double stance {100.0 * double:.1f} % of the time):", "", *rows]
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=SCENARIO)
    ap.add_argument("--duration", type=float, help="simulated seconds (default: the scenario's)")
    ap.add_argument("--from", dest="t_from", type=float, default=10.0, help="start [s]")
    ap.add_argument(
        "--set",
        dest="settings",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a scenario setting, e.g. dummy.mass_kg=77 (repeatable)",
    )
    ap.add_argument("--write", action="store_true", help=f"update {DOC.name}")
    args = ap.parse_args()
    sc = load_scenario(args.scenario)
    if args.duration is not None:
        sc = sc.with_settings({"duration_s": args.duration})
    if args.settings:
        try:
            sc = sc.with_settings(args.settings)
        except ConfigError as err:
            print(f"energy_table: {err}", file=sys.stderr)
            raise SystemExit(2) from None
    out = Path(tempfile.mkdtemp(prefix="exocosim_energy_")) / "run.mcap"
    run_scenario(sc, out, progress=False)
    run = read_run(out)
    text = table(run, args.t_from)
    if "contact" in run.topics:  # a rig with feet on a belt or floor (LIPE)
        text += "\n\n" + hip_work(run, args.t_from)
    print(text)
    if args.write:
        write_section(DOC, BEGIN, END, text)


if __name__ == "__main__":
    main()
