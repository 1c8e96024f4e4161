"""bench/rtf_cosim_vs_exudyn.py's baselines (the bench itself is not run in CI): the floor
loop (the PD law on its precomputed reference) drives the rig exactly as the controller's
Python reference does, so the two "alone" runs are the same gait; the co-simulation's loop
timing brackets its steps; the interleaved loops (the headline) take their turns, LIPE's and
AutoLEE-II's."""

from __future__ import annotations

import importlib.util
import sys

from cosim.scenario import PROJECT_ROOT, load_scenario

_spec = importlib.util.spec_from_file_location(
    "rtf_bench", PROJECT_ROOT / "bench" / "rtf_cosim_vs_exudyn.py"
)
rtf = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = rtf  # dataclasses look their module up there
_spec.loader.exec_module(rtf)


def _scenario(seconds: float):
    sc = load_scenario(PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml")
    return sc.model_copy(update={"duration_s": seconds})


def test_floor_is_the_controllers_gait():
    # 0.6 s: past the start-up of the gait's ramp, both hips moving
    sc = _scenario(0.6)
    t_floor, y_floor = rtf.run_exudyn_alone(sc, floor=True)
    t_ref, y_ref = rtf.run_exudyn_alone(sc, floor=False)
    assert y_floor == y_ref  # bit for bit: the same torques every step
    # the hips apart (at rest they are level): the ramped-up gait, not a rest state
    assert abs(y_ref[0] - y_ref[1]) > 1e-3
    for t in (t_floor, t_ref):
        assert 0.0 < t.loop_wall < t.wall and 0.0 < t.loop_cpu <= t.cpu


def test_cosim_loop_timing_brackets_the_steps(tmp_path):
    sc = _scenario(0.2)
    mech = {"mechanics only": 0}
    t = rtf.run_cosim(sc, tmp_path / "x.mcap", mech)
    assert 0.0 < mech["mechanics only"] / 1e9 < t.loop_wall < t.wall


def test_interleaved_loops_take_turns_and_keep_the_same_gait(tmp_path):
    # 1.2 s in chunks of 500 steps: two chunks inside the co-simulation's loop, the rest
    # after it; run_interleaved asserts that the floor and the controller end in the same state
    sc = _scenario(1.2)
    per_step = rtf.run_interleaved(sc, tmp_path / "x.mcap", chunk=500)
    assert set(per_step) == {"co-simulation", "floor", "with Python controller"}
    for wall, cpu in per_step.values():
        assert 0.0 < wall < 0.1 and 0.0 < cpu < 0.1  # seconds per 1 ms step


def test_interleaved_autolee2_against_its_python_controller_loop(tmp_path):
    sc = load_scenario(PROJECT_ROOT / "scenarios" / "autolee2_squat.yaml")
    sc = sc.model_copy(update={"duration_s": 0.6})
    per_step = rtf.run_interleaved(sc, tmp_path / "a.mcap", chunk=250)
    assert set(per_step) == {"co-simulation", "with Python controller"}  # no floor here
    for wall, cpu in per_step.values():
        assert 0.0 < wall < 1.0 and 0.0 < cpu < 1.0
