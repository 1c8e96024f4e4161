"""Real-time factor of the full co-simulation vs the Exudyn model alone, in one run.

    .venv/bin/python bench/rtf_cosim_vs_exudyn.py [--seconds 20] [--scenario FILE] [--repeats 3]

(LIPE and AutoLEE-II scenarios: e.g. --scenario scenarios/autolee2_squat.yaml --seconds 4)

1. full co-simulation (Exudyn + electrical + controller FMU + CAN + MCAP recording +
   online checks) of the scenario for ``--seconds`` simulated seconds;
2. the Exudyn model alone on the same gait: the same rig, the same belt ramp, hip torques
   from the Python reference of the same PD controller (a few float operations per step,
   no electrical model, no bus, no recording); AutoLEE-II: the 3D model as the device
   builds it, ideal joint torques from the zmp_com Python reference (whose preview control
   costs ~20 us per step: part of "alone");
1 and 2 alternate ``--repeats`` times; the best wall time of each gives the ratio (the
machine's speed drifts by up to ~1.8x over minutes: the pairs show the spread); the runs of
1 time their mechanics' steps (one wrapper), which gives the cost of everything else per
step without the instrumentation of 3;
3. the co-simulation again with every component call timed, for µs per step per component
   (the timers add ~0.2 µs per call; 'master' is the remainder: wiring, routing, checks).

The ratio is also given from the main thread's CPU time of the same runs (less sensitive to
the virtual machine's stolen time: see ``CPU``).

Reported as ratios measured in this one run (DESIGN.md: speed targets are benchmarks, not
timed unit tests).  Interleave nothing else on the machine while it runs.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from controller.gait_reference import ramp
from controller.pd_trajectory import PdTrajectory, PdTrajectoryParams
from cosim.devices import DEVICES
from cosim.master import Master, controller_parameters
from cosim.scenario import PROJECT_ROOT, load_scenario
from mechanics.lipe_rig import LipeRigParams, LipeTreadmillRig

# main-thread CPU seconds of each run, appended in call order by the run functions: on a
# virtual machine whose host takes time away ("steal", up to 50 % here) wall times wander by
# up to ~2x between runs; the simulating thread's CPU time wanders less (measured: pairs
# 0.68-0.82 against 0.64-0.78 by wall time in one run).  Its ratio estimates the wall-clock
# ratio of an uncontended machine (the recorder's child process runs on the other core).
CPU: list[list[float]] = [[]]


def run_cosim(sc, out: Path, timers: dict | None = None) -> float:
    """Wall time of a full co-simulation run; ``timers``: every component timed (the
    instrumented run), else only the mechanics (``timers`` of one key, filled anyway when a
    dict with the key "mechanics only" is passed: one wrapper, ~0.3 us per step)."""
    m = Master(sc, out)
    if timers is not None and set(timers) == {"mechanics only"}:
        m.mech.step = _timed(m.mech.step, "mechanics only", timers)
    elif timers is not None:
        _instrument(m, timers)
    t0, c0 = time.perf_counter(), time.thread_time()
    res = m.run(progress=False)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    assert res.status == "completed", res.error
    CPU[-1].append(cpu)
    return wall


def run_autolee2_alone(sc) -> float:
    from controller.zmp_com import ZmpCom, ZmpComParams

    dev = DEVICES[sc.device]
    mech = dev.build(sc, dev, sc.step_s)
    params = controller_parameters(sc, mech, ZmpComParams.names())
    ctrl = ZmpCom(ZmpComParams(**params))
    mech.initialize(0.0)
    h, y, u, mode = sc.step_s, mech.y, mech.u, sc.controller.mode
    t0, c0 = time.perf_counter(), time.thread_time()
    for k in range(sc.n_steps):
        t = k * h
        out = ctrl.step(t, y[:12], y[12:24], None, y[30], y[31], mode, y[24:26] + y[48:52])
        u[:12] = out.tau_cmd
        mech.step(t, h)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    mech.terminate()
    CPU[-1].append(cpu)
    return wall


def run_exudyn_alone(sc) -> float:
    if sc.device == "autolee2":
        return run_autolee2_alone(sc)
    mech_file = DEVICES[sc.device].mechanics_file
    rig = LipeTreadmillRig(
        LipeRigParams.from_yaml(mech_file, dummy_mass_kg=sc.body.mass_kg), step_size_s=sc.step_s
    )
    g = sc.gait
    names = PdTrajectoryParams.names()
    ctrl = PdTrajectory(PdTrajectoryParams(**controller_parameters(sc, rig, names)))
    rig.initialize(0.0)
    h = sc.step_s
    y, u = rig.y, rig.u
    t0, c0 = time.perf_counter(), time.thread_time()
    for k in range(sc.n_steps):
        t = k * h
        tau, _, _, _ = ctrl.step(t, [y[0], y[1]], [y[6], y[7]], [0.0, 0.0], 1)
        u[0], u[1] = tau[0], tau[1]
        u[2] = g.speed_mps * ramp(t, g.ramp_s)
        rig.step(t, h)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    rig.terminate()
    CPU[-1].append(cpu)
    return wall


def _timed(fn, key, timers):
    pc = time.perf_counter_ns

    def wrapper(*a, **kw):
        t0 = pc()
        r = fn(*a, **kw)
        timers[key] += pc() - t0
        return r

    return wrapper


def _instrument(m: Master, timers: dict) -> None:
    m.mech.step = _timed(m.mech.step, "mechanics (Exudyn)", timers)
    m.elec.step = _timed(m.elec.step, "electrical", timers)
    m.ctrl.step = _timed(m.ctrl.step, "controller FMU", timers)
    # the native protocol's per-bus links (cosim/master.py): their send (fault injection
    # included), the bus, the router; encoding in the nodes
    for link in m.links:
        link.send = _timed(link.send, "CAN bus", timers)
        link.bus.advance = _timed(link.bus.advance, "CAN bus", timers)
        link.router.deliver = _timed(link.router.deliver, "CAN decode + routing", timers)
    m.ctrl_node.sync_frame = _timed(m.ctrl_node.sync_frame, "CAN encode", timers)
    m.ctrl_node.command_frames = _timed(m.ctrl_node.command_frames, "CAN encode", timers)
    for d in m.drives:
        d.feedback_frame = _timed(d.feedback_frame, "CAN encode", timers)
    m._record = _timed(m._record, "recording (MCAP)", timers)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--scenario", default=str(PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml")
    )
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument(
        "--repeats", type=int, default=3, help="alternating co-sim / alone pairs (default 3)"
    )
    args = ap.parse_args()
    sc = load_scenario(args.scenario).model_copy(update={"duration_s": args.seconds})
    walls_full: list[float] = []
    walls_mech: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        # alternated, so a change of the machine's speed during the run hits both sides
        rest: list[float] = []  # co-sim wall minus its mechanics' (the rest of the chain)
        for _ in range(max(1, args.repeats)):
            mech = {"mechanics only": 0}
            walls_full.append(run_cosim(sc, Path(tmp) / "full.mcap", mech))
            rest.append(walls_full[-1] - mech["mechanics only"] / 1e9)
            walls_mech.append(run_exudyn_alone(sc))
        timers: dict[str, int] = defaultdict(int)
        wall_timed = run_cosim(sc, Path(tmp) / "timed.mcap", timers)
    T = sc.duration_s
    n = sc.n_steps
    wall_full, wall_mech = min(walls_full), min(walls_mech)
    print(f"scenario {sc.name}, {T:g} s simulated, {n} steps of {sc.step_s * 1e3:g} ms")
    print(f"best of {len(walls_full)} alternating runs each:")
    print(
        f"full co-simulation : wall {wall_full:8.2f} s  RTF {T / wall_full:7.3f}  "
        f"{wall_full / n * 1e6:7.1f} us/step"
    )
    print(
        f"Exudyn model alone : wall {wall_mech:8.2f} s  RTF {T / wall_mech:7.3f}  "
        f"{wall_mech / n * 1e6:7.1f} us/step"
    )
    cpu = CPU[-1][: 2 * len(walls_full)]  # co-sim, alone, co-sim, alone, ...
    cpu_full, cpu_mech = cpu[0::2], cpu[1::2]
    pairs = sorted(m / f for f, m in zip(walls_full, walls_mech, strict=True))
    print(
        f"ratio RTF(co-sim) / RTF(Exudyn alone) = {wall_mech / wall_full:.3f} (best / best); "
        f"per pair {' '.join(f'{r:.3f}' for r in pairs)}"
    )
    cpairs = sorted(m / f for f, m in zip(cpu_full, cpu_mech, strict=True))
    print(
        f"main-thread CPU time: co-sim {min(cpu_full) / n * 1e6:.1f} us/step, alone "
        f"{min(cpu_mech) / n * 1e6:.1f} us/step, ratio {min(cpu_mech) / min(cpu_full):.3f} "
        f"(best / best); per pair {' '.join(f'{r:.3f}' for r in cpairs)}"
    )
    print(
        f"co-simulation minus its mechanics (the rest of the chain, uninstrumented): best "
        f"{min(rest) / n * 1e6:.1f} us/step; per run {' '.join(f'{r / n * 1e6:.1f}' for r in rest)}"
    )
    print(f"per component (instrumented run, wall {wall_timed:.2f} s):")
    total = wall_timed * 1e9
    for key, ns in sorted(timers.items(), key=lambda kv: -kv[1]):
        print(f"  {key:24s} {ns / n / 1e3:8.2f} us/step  {100 * ns / total:5.1f} %")
    rest = total - sum(timers.values())
    print(f"  {'master + checks':24s} {rest / n / 1e3:8.2f} us/step  {100 * rest / total:5.1f} %")


if __name__ == "__main__":
    main()
