"""Memory over a long full-fidelity run: does the co-simulation's resident memory stay flat?

    .venv/bin/python bench/memory_long_run.py [--seconds 600] [--scenario FILE]

Runs the scenario (default: the LIPE 4.5 h endurance scenario in full fidelity, cut to
``--seconds`` simulated seconds; results to a temporary MCAP) and samples the resident set
size of the process and its MCAP recorder process (/proc/<pid>/statm) every 10 simulated
seconds from a step hook.  Reports
the RSS after start-up and at the end, and the growth rate over the second half of the run
(least squares, MB per simulated hour) with its extrapolation to 4.5 h.  A leak of one
small object per 1 ms step (~50 bytes) would show as ~0.8 GB per simulated hour.

Memory, like speed, is measured here rather than in a unit test (the allocator returns
memory in pages, so RSS moves in steps of a few MB); tests/cosim/test_memory.py runs a
shortened form of the same measurement in CI with a coarse bound.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import tempfile
import time
from pathlib import Path

from cosim.master import Master
from cosim.scenario import PROJECT_ROOT, load_scenario

PAGE = os.sysconf("SC_PAGE_SIZE")


def rss_mb() -> float:
    """Resident set size of this process and its child processes (the MCAP recorder,
    cosim/recorder_process.py) [MB]; pages the fork still shares count twice."""
    total = 0
    for pid in ["self", *(str(p.pid) for p in multiprocessing.active_children())]:
        with open(f"/proc/{pid}/statm") as f:
            total += int(f.read().split()[1])
    return total * PAGE / 1e6


def sample_run(scenario_path: Path, seconds: float, every_s: float = 10.0):
    """(simulated times [s], RSS [MB], wall time [s]) of a full-fidelity run."""
    sc = load_scenario(scenario_path)
    sc = sc.model_copy(
        update={
            "duration_s": seconds,
            "endurance": sc.endurance.model_copy(update={"mode": "full"}),
        }
    )
    ts: list[float] = []
    mb: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        m = Master(sc, Path(tmp) / "long.mcap")
        next_t = [0.0]

        def hook(t: float) -> None:
            if t >= next_t[0] - 1e-9:
                ts.append(t)
                mb.append(rss_mb())
                next_t[0] += every_s

        m.step_hooks.append(hook)
        wall = time.perf_counter()
        m.run(progress=False)
        wall = time.perf_counter() - wall
    return ts, mb, wall


def slope_per_hour(ts: list[float], mb: list[float]) -> float:
    """Least-squares growth of the second half of the samples [MB per simulated hour]."""
    half = len(ts) // 2
    x, y = ts[half:], mb[half:]
    if len(x) < 2:
        return 0.0
    xm, ym = sum(x) / len(x), sum(y) / len(y)
    sxx = sum((a - xm) ** 2 for a in x)
    return 3600.0 * sum((a - xm) * (b - ym) for a, b in zip(x, y, strict=True)) / sxx


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--scenario", default=str(PROJECT_ROOT / "scenarios" / "lipe_endurance_4h30.yaml")
    )
    ap.add_argument("--seconds", type=float, default=600.0)
    args = ap.parse_args()
    ts, mb, wall = sample_run(Path(args.scenario), args.seconds)
    rate = slope_per_hour(ts, mb)
    name = Path(args.scenario).name
    print(f"{name}, full fidelity, {args.seconds:g} s simulated, wall {wall:.0f} s")
    print("  RSS [MB] every 60 s: " + " ".join(f"{v:.1f}" for v in mb[::6]))
    print(f"  RSS after start-up {mb[1]:.1f} MB (t = {ts[1]:g} s), at the end {mb[-1]:.1f} MB")
    print(f"  growth over the second half: {rate:+.2f} MB per simulated hour "
          f"-> {rate * 4.5:+.1f} MB over 4.5 h")  # fmt: skip


if __name__ == "__main__":
    main()
