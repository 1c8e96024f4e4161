"""CUHK-EXO preset end to end (issue 5): the sagittal exoskeleton + paraplegic wearer + two
crutches, the patient's arms in the mechanics, 4 drives on one CAN FD bus, the odom FMU.  A
shortened run of the shipped crutch walk (the whole 66 s walk is ~20 s wall:
docs/decisions.md, "CUHK-EXO preset"): the first single step is taken, the crutches swing,
the wearer does not fall and the scenario's force / torque / bus checks pass."""

import pytest

from cosim.devices import DEVICES
from cosim.master import run_scenario
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, EventSpec, load_scenario

WALK = PROJECT_ROOT / "scenarios" / "cuhk_exo_walk.yaml"


def test_the_walk_starts_inside_its_checks(tmp_path):
    sc = load_scenario(WALK).model_copy(update={"duration_s": 5.0})  # start ramp + 1st step
    out = tmp_path / "walk.mcap"
    result = run_scenario(sc, out, progress=False)
    assert result.status == "completed", result.error
    v = {x.name: x for x in result.verdicts}
    for name in ("did_not_fall", "crutch_force_peak", "joint_torque_peak", "bus_load",
                 "winding_temperature", "battery_never_cut_off"):  # fmt: skip
        assert v[name].ok, v[name].label
    assert not v["walked_10_steps"].ok  # 5 s of 66
    run = read_run(out)
    c = run.topics["contact"]
    fl, fr = c.column("foot_x_l"), c.column("foot_x_r")
    # the left leg swung in the first SLSP (in the 3 s ramp): it is ahead of the right one
    assert fl[-1] - fr[-1] > 0.07  # measured 0.095 (0.146 at the end of the step, 6 s)
    assert c.column("crutch_swings")[-1] == 2  # both crutches moved forward in the DLSP
    assert c.column("crutch_fn_l").max() > 100.0 and c.column("arm_push_l").max() > 50.0
    for f in ("sole_fn_heel_l", "cop_x", "cog_x", "cog_y", "support_fn", "front_foot_x"):
        assert f in c.fields


def test_the_patient_starts_walking_with_the_controllers_walk_mode():
    dev = DEVICES["cuhk_exo"]
    sc = load_scenario(WALK)
    assert dev.build(sc, dev, 1e-3)._arm_clock.walk_start_s == 0.0
    ctrl = sc.controller.model_copy(update={"mode": 0, "parameters": {"step_period_s": 5.0}})
    ev = EventSpec(at_s=2.5, action="set_mode", value=1.0)
    later = sc.model_copy(update={"controller": ctrl, "events": (ev,)})
    clock = dev.build(later, dev, 1e-3)._arm_clock
    assert clock.walk_start_s == pytest.approx(2.5) and clock.step_period_s == 5.0
    stand = sc.model_copy(update={"controller": ctrl})
    assert dev.build(stand, dev, 1e-3)._arm_clock.walk_start_s is None
