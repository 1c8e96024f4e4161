"""The master's port copies (cosim/master.py _wire_plans): the C copy (cosim/native/wiring.c)
equals the Python loop, and a bad plan changes nothing; the recorded sample's C gather equals
its Python twin."""

from __future__ import annotations

import random
from array import array

import pytest

from cosim import master


@pytest.fixture()
def c_copy():
    if master._c_copy is None:
        pytest.skip("no C compiler or Python headers: the Python loop runs")
    return master._c_copy


def _plan(rng: random.Random, lists: list[list]) -> tuple:
    out = []
    for _ in range(40):
        d, s = rng.choice(lists), rng.choice(lists)
        out.append((d, rng.randrange(len(d)), s, rng.randrange(len(s))))
    return tuple(out)


def test_c_copy_equals_the_python_loop(c_copy):
    rng = random.Random(2)
    a = [[rng.random() for _ in range(n)] for n in (3, 7, 12)]
    b = [list(x) for x in a]
    plan_a = _plan(random.Random(9), a)
    plan_b = tuple((b[a.index(d)], i, b[a.index(s)], j) for d, i, s, j in plan_a)
    c_copy(plan_a)
    master._copy(plan_b)
    assert a == b
    assert any(x is y for x in a[0] for y in a[1] + a[2])  # the same objects, not copies


def test_c_copy_rejects_a_bad_plan_before_copying(c_copy):
    dst, src = [0.0, 0.0], [1.0, 2.0]
    with pytest.raises(IndexError, match="entry 1"):
        c_copy(((dst, 0, src, 0), (dst, 0, src, 5)))
    with pytest.raises(TypeError, match="entry 1"):
        c_copy(((dst, 1, src, 1), (dst, 0, (1.0,), 0)))
    assert dst == [0.0, 0.0]


@pytest.fixture()
def c_gather():
    if master._c_gather is None:
        pytest.skip("no C compiler or Python headers: the Python loop runs")
    return master._c_gather


def test_c_gather_equals_the_python_twin(c_gather):
    rng = random.Random(5)
    lists = [[rng.choice((rng.gauss(0.0, 1e3), -0.0, float("nan"), 7, True)) for _ in range(n)]
             for n in (4, 9, 23)]  # fmt: skip
    plan = []
    for _ in range(30):
        y = rng.choice(lists)
        a = rng.randrange(len(y))
        plan.append((y, a, rng.randrange(a, len(y) + 1)))  # empty ranges too
    plan = tuple(plan)
    n = sum(b - a for _, a, b in plan)
    c_out, py_out = array("d", bytes(8 * n)), array("d", bytes(8 * n))
    c_gather(plan, c_out)
    master._gather(plan, py_out)
    expected = array("d", [float(v) for y, a, b in plan for v in y[a:b]])
    assert c_out.tobytes() == py_out.tobytes() == expected.tobytes()  # -0.0, NaN: bit for bit


def test_c_gather_rejects_what_does_not_fit(c_gather):
    y = [1.0, 2.0, 3.0]
    out = array("d", bytes(16))
    with pytest.raises(ValueError, match="1 values for 2 places"):
        c_gather(((y, 0, 1),), out)
    with pytest.raises(IndexError, match="entry 1"):
        c_gather(((y, 0, 1), (y, 2, 4)), out)
    with pytest.raises(IndexError, match="entry 0"):
        c_gather(((y, 0, 3),), out)  # more values than places
    with pytest.raises(TypeError, match="entry 0"):
        c_gather((((1.0, 2.0), 0, 2),), out)
    with pytest.raises(TypeError, match="real number"):
        c_gather((([1.0, "x"], 0, 2),), out)
    with pytest.raises(TypeError, match="doubles"):
        c_gather(((y, 0, 2),), array("f", bytes(8)))


@pytest.mark.parametrize("use_c", [True, False], ids=["c", "python"])
def test_a_nan_sensor_value_fails_the_step_naming_the_drive(tmp_path, monkeypatch, use_c):
    """The feedback frames of a step (NativeLink.begin_step, in C: can_frames.c
    feedback_step): a NaN joint angle fails the run with the drive's StepError, the same
    message on both paths, and the MCAP keeps what was computed."""
    import math

    import cosim.can_nodes as cn
    from cosim.errors import StepError
    from cosim.results import read_run
    from cosim.scenario import PROJECT_ROOT, load_scenario

    if use_c and cn._c_nodes is None:
        pytest.skip("no C helpers")
    if not use_c:
        monkeypatch.setattr(cn, "_c_nodes", None)
    sc = load_scenario(PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml")
    sc = sc.model_copy(update={"duration_s": 0.05})
    m = master.Master(sc, tmp_path / "nan.mcap")
    step = m.mech.step

    def poisoned(t, h):
        step(t, h)
        if t >= 0.02:
            m.mech.y[m._m_q] = math.nan

    m.mech.step = poisoned
    with pytest.raises(StepError) as err:
        m.run(progress=False)
    assert str(err.value).startswith(
        "t = 0.021 s: StepError: DRIVE_L: DriveFeedback_1.joint_angle is NaN"
    )  # the step after the poisoned output: its feedback frames
    assert err.value.component == "DRIVE_L"
    assert read_run(tmp_path / "nan.mcap").last_json("/summary")["status"] == "failed"


def test_drive_setpoints_in_c_equal_the_python_loop(tmp_path):
    """The master's drive loop (watchdogs at the step boundary, setpoints into the
    electrical inputs): can_frames.c drive_setpoints against master._drive_setpoints, on
    drives that get commands, miss them (zero and hold policy), get disabled and faulted."""
    import cosim.can_nodes as cn
    from cosim.can_db import dbc_text

    if cn._c_nodes is None:
        pytest.skip("no C helpers")
    path = tmp_path / "lipe.dbc"
    path.write_text(dbc_text("lipe"))
    db = cn.load_dbc(path)
    rng = random.Random(6)

    def run(use_c: bool) -> list:
        drives = [cn.DriveNode(db, i + 1, i, 0.003, ("zero", "hold")[i]) for i in range(2)]
        ctrl = cn.ControllerNode(db, 2)
        timed_out, eu, out = [False, False], [0.0] * 6, []
        fn = cn._c_nodes.drive_setpoints if use_c else master._drive_setpoints
        rng.seed(6)
        for d in drives:
            d.arm(0)
        for k in range(400):
            t = k * 1_000_000
            if rng.random() < 0.6:  # a command arrives
                frames = ctrl.command_frames([5.0, -3.0], rng.random() < 0.9, t)
                for d, f in zip(drives, frames, strict=True):
                    d.on_frame(f, t)
            drives[0].fault = rng.random() < 0.05
            changed = fn(drives, t + 999_999, timed_out, eu, 2)
            for i in changed:
                timed_out[i] = drives[i].timed_out
            out.append((changed, repr(eu), [d.timeouts for d in drives]))
        return out

    with_c = run(True)
    assert with_c == run(False)
    assert any(c for c, _, _ in with_c)  # the watchdogs did change state
