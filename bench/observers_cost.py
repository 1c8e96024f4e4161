"""Per-step cost of the master's observers and of the CAN router, C vs Python, in one process.

    .venv/bin/python bench/observers_cost.py [--scenario FILE] [--seconds 5] [--calls 20000]

Runs the scenario for ``--seconds`` (a cycle in progress, every check past its start), then
times ``--calls`` updates of its CycleMetrics and CheckObserver and deliveries of one step's
feedback frames (SYNC + one per drive) through its router, alternately with the C updates
(cosim/native/observers.c, can_frames.c ``route``) and with their Python twins, three
rounds of five repeats each; prints the best of each.  Same process, same objects: the
machine's speed state (which drifts by up to ~1.8x here) cancels out of the comparison.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import cosim.can_nodes as can_nodes
import cosim.checks as checks
import cosim.cycle_metrics as cycle_metrics
from cosim.checks import CheckObserver
from cosim.master import Master
from cosim.scenario import PROJECT_ROOT, load_scenario


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=str(PROJECT_ROOT / "scenarios/lipe_treadmill_quick.yaml"))
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--calls", type=int, default=20000)
    a = ap.parse_args()
    sc = load_scenario(Path(a.scenario)).model_copy(update={"duration_s": a.seconds})
    m = Master(sc, Path(tempfile.mkdtemp()) / "observers_cost.mcap")
    m.run(progress=False)
    native = (cycle_metrics._c, checks._c, can_nodes._route)
    if None in native:
        raise SystemExit("the C helpers are not built here (no compiler or Python headers)")
    cyc = m.cycle_metrics
    if cyc is not None:
        cyc._t0 = 0.0  # accumulate as within a cycle
    obs = CheckObserver(sc.checks, m._check_src)
    link = m.links[0]
    t_ns = m.h_ns * sc.n_steps
    frames = [link.ctrl_node.sync_frame(t_ns)] + [
        d.feedback_frame(0.1, 0.2, 3.0, 40.0, t_ns) for _, d in link._drive_nodes
    ]
    ns = [t_ns + 1000 * i for i in range(len(frames))]
    t_end = sc.duration_s
    cases = [
        ("check_obs.update", lambda: obs.update(t_end)),
        ("router.deliver (1 step of feedback)", lambda: link.router.deliver(frames, ns)),
    ]
    if cyc is not None:
        cases.insert(0, ("cycle_metrics.update", lambda: cyc.update(t_end, m.h)))
    pc = time.perf_counter_ns

    def best(fn, use_c: bool) -> float:
        cycle_metrics._c, checks._c, can_nodes._route = native if use_c else (None,) * 3
        b = float("inf")
        for _ in range(5):
            t0 = pc()
            for _ in range(a.calls):
                fn()
            b = min(b, (pc() - t0) / a.calls / 1e3)
        return b

    print(f"scenario {sc.name}; best of 3 x 5 repeats of {a.calls} calls")
    for label, fn in cases:
        py = min(best(fn, False) for _ in range(3))
        c = min(best(fn, True) for _ in range(3))
        print(f"  {label:38s} Python {py:6.2f} us   C {c:6.2f} us")
    cycle_metrics._c, checks._c, can_nodes._route = native


if __name__ == "__main__":
    main()
