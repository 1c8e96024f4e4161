"""SIGINT / SIGTERM end a run cleanly wherever they land, and a SIGKILL leaves a recoverable
file (cosim/interrupts.py, cosim/recorder_process.py, cosim/recover.py).

The known windows where an exception raised by a handler did harm -- inside Exudyn's pre-step
callback, between a pipe message's header and its payload to the recorder child -- and 20
random instants: every run ends ``interrupted`` with its signal, an ``error`` event, its
summary and a file that the standard ``mcap`` reader reads.
"""

import json
import mmap
import os
import random
import signal
import struct
import subprocess
import sys
import textwrap
import threading
import time
from multiprocessing import connection
from pathlib import Path

import pytest
from mcap.reader import make_reader

from cosim.master import Master
from cosim.recover import recover
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario
from mechanics.stepping import StepSolver

QUICK = PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml"
EXOCOSIM = [sys.executable, "-m", "cosim.cli"]


def _scenario(duration_s: float):
    return load_scenario(QUICK).model_copy(update={"duration_s": duration_s})


def read_standard(path: Path) -> tuple[dict[str, list[dict]], float]:
    """JSON records per topic and the latest log time [s], read by the mcap package's
    standard reader (it needs the summary section: a complete file)."""
    out: dict[str, list[dict]] = {}
    t_last = 0
    with open(path, "rb") as f:
        reader = make_reader(f)
        assert reader.get_summary() is not None
        for _, channel, message in reader.iter_messages():
            t_last = max(t_last, message.log_time)
            if channel.message_encoding == "json":
                out.setdefault(channel.topic, []).append(json.loads(message.data))
    return out, t_last * 1e-9


def assert_interrupted(path: Path, signum: int) -> dict:
    topics, _ = read_standard(path)
    name = signal.Signals(signum).name
    errors = [e for e in topics["/events"] if e["kind"] == "error"]
    assert [(e["reason"], e["signal"]) for e in errors] == [("interrupted", name)]
    (summary,) = topics["/summary"]
    assert summary["status"] == "interrupted" and name in summary["error"]
    assert len(topics["/checks"]) == len(load_scenario(QUICK).checks)  # evaluated on what ran
    return summary


def _run_interrupted(tmp_path: Path, signum=signal.SIGINT, duration_s=3.0, hook=None):
    path = tmp_path / "r.mcap"
    master = Master(_scenario(duration_s), path)
    if hook is not None:
        master.step_hooks.append(hook)
    result = master.run(progress=False)
    assert result.status == "interrupted" and result.signum == signum
    assert 0.0 < result.t_end_s < duration_s
    assert_interrupted(path, signum)
    return result


def test_a_signal_inside_exudyns_pre_step_callback(tmp_path, monkeypatch):
    """Exudyn wrapped an exception raised there as a model error: the run 'failed'."""
    init, steps, fired = StepSolver.initialize, [0], []

    def initialize(self):
        init(self)
        inner = self.pre_step

        def pre_step(mbs, t):
            if steps[0] == 200 and not fired:  # in the master's step 201
                fired.append(t)
                os.kill(os.getpid(), signal.SIGINT)  # its handler runs in here
            return inner(mbs, t)

        self._mbs.SetPreStepUserFunction(pre_step)
        self.pre_step = pre_step

    def count(t):
        steps[0] += 1

    monkeypatch.setattr(StepSolver, "initialize", initialize)
    result = _run_interrupted(tmp_path, hook=count)
    assert fired and result.steps == 201  # stopped at the next step boundary


def test_a_signal_between_a_pipe_messages_header_and_payload(tmp_path, monkeypatch):
    """The recorder child waited for the rest of a message cut by the exception."""
    send, headers = connection.Connection._send, []

    def _send(self, buf, *args):
        out = send(self, buf, *args)
        if len(buf) == 4:  # a large message's header: its payload is the next _send
            headers.append(len(buf))
            if len(headers) == 6:
                os.kill(os.getpid(), signal.SIGTERM)  # its handler runs here
        return out

    monkeypatch.setattr(connection.Connection, "_send", _send)
    t0 = time.perf_counter()
    _run_interrupted(tmp_path, signal.SIGTERM)
    assert len(headers) >= 6
    assert time.perf_counter() - t0 < 30.0  # no wait on a half message


@pytest.mark.long
def test_signals_at_random_instants(tmp_path):
    """20 runs, each signalled by a thread at a random wall-clock instant of its loop.

    The run lasts several times the longest delay, so nearly every signal lands inside it; one
    that lands after the run (a fast machine) meets the test's own handler, not the default
    one, which would end pytest itself."""
    rng = random.Random(20261225)
    late: list[int] = []
    old: dict = {}
    th = None
    interrupted = 0
    try:
        for s in (signal.SIGINT, signal.SIGTERM):
            old[s] = signal.signal(s, lambda n, _f: late.append(n))
        for i in range(20):
            signum = rng.choice((signal.SIGINT, signal.SIGTERM))
            delay = rng.uniform(0.0, 0.4)
            path = tmp_path / f"r{i}.mcap"
            master = Master(_scenario(6.0), path)
            started = threading.Event()
            master.step_hooks.append(lambda t, s=started: s.set())

            def send(s=signum, d=delay, ev=started):
                if ev.wait(30.0):  # no signal for a run that never stepped
                    time.sleep(d)
                    os.kill(os.getpid(), s)

            th = threading.Thread(target=send)
            th.start()
            result = master.run(progress=False)
            th.join()
            if result.status == "completed":  # the signal came after the last step:
                # in the run's close (the master's handler: result.signum) or after it (ours)
                time.sleep(0.05)
                got = late.pop() if late else result.signum
                assert got == signum, (i, delay)
                continue
            assert (result.status, result.signum) == ("interrupted", signum), (i, delay)
            assert_interrupted(path, signum)
            interrupted += 1
    finally:
        if th is not None:
            th.join()  # its signal must meet our handler, whatever ended the loop
        for s, h in old.items():
            signal.signal(s, h)
    assert not late and interrupted >= 15


def _cli(args, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        EXOCOSIM + args,
        cwd=PROJECT_ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        **kw,
    )


def _wait_for(path: Path, proc: subprocess.Popen, timeout_s: float = 60.0) -> None:
    t0 = time.monotonic()
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout_s
        time.sleep(0.02)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_the_cli_exits_128_plus_the_signal(tmp_path, signum):
    out, junit = tmp_path / "r.mcap", tmp_path / "r.xml"
    proc = _cli(["run", str(QUICK), "-q", "--duration", "30", "-o", str(out), "--junit",
                 str(junit)])  # fmt: skip
    try:
        _wait_for(out, proc)
        time.sleep(1.0)
        os.killpg(proc.pid, signum)  # the whole group, as a terminal or CI runner does
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 128 + signum, err
    summary = assert_interrupted(out, signum)
    xml = junit.read_text()
    assert 'errors="1"' in xml and f"interrupted by {signal.Signals(signum).name}" in xml
    assert f"t = {summary['t_end_s']:.3f} s" in xml
    res = subprocess.run(EXOCOSIM + ["check", str(out)], cwd=PROJECT_ROOT, capture_output=True,
                         text=True)  # fmt: skip
    assert res.returncode == 2 and "did not complete" in res.stderr


# A run whose step hook writes the simulated time reached into a shared page, so that the
# test knows how far the run got when it was killed.
_DRIVER = textwrap.dedent(
    """
    import mmap, struct, sys
    from pathlib import Path
    from cosim.master import Master
    from cosim.scenario import load_scenario
    sc = load_scenario(sys.argv[1]).model_copy(update={"duration_s": 60.0})
    m = Master(sc, Path(sys.argv[2]))
    with open(sys.argv[3], "r+b") as f:
        page = mmap.mmap(f.fileno(), 8)
    m.step_hooks.append(lambda t: struct.pack_into("d", page, 0, t))
    m.run(progress=False)
    """
)


@pytest.mark.long
def test_after_sigkill_of_the_process_group_all_but_the_last_second_is_recovered(tmp_path):
    out, reached = tmp_path / "k.mcap", tmp_path / "t"
    reached.write_bytes(bytes(8))
    proc = subprocess.Popen(
        [sys.executable, "-c", _DRIVER, str(QUICK), str(out), str(reached)],
        cwd=PROJECT_ROOT,
        start_new_session=True,
        stderr=subprocess.PIPE,
    )
    try:
        _wait_for(out, proc)
        time.sleep(3.0)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(30)
    with open(reached, "rb") as f:
        t_killed = struct.unpack("d", mmap.mmap(f.fileno(), 8, access=mmap.ACCESS_READ))[0]
    assert t_killed > 2.0
    with open(out, "rb") as f, pytest.raises(Exception):  # noqa: B017 - no summary: refused
        make_reader(f).get_summary()
    rec = recover(out)
    topics, t_last = read_standard(rec.path)
    assert t_killed - 1.0 <= t_last <= t_killed + 1e-9
    assert topics["/summary"][0]["status"] == "incomplete"
    assert [e["reason"] for e in topics["/events"] if e["kind"] == "error"] == ["incomplete"]
    res = subprocess.run(EXOCOSIM + ["check", str(out)], cwd=PROJECT_ROOT, capture_output=True,
                         text=True)  # fmt: skip
    assert res.returncode == 2 and "incomplete" in res.stderr, res.stdout + res.stderr


# -- a controller FMU that crashes, hangs or is slow (tests/fmus/crash_shim.c) ---------------
def _crash_run(tmp_path, crash_fmu, crash_scenario, kind, at_s=0.6, duration_s=5.0):
    path, env = crash_scenario(tmp_path, crash_fmu, at_s, kind, duration_s)
    out, junit, tmp = tmp_path / "c.mcap", tmp_path / "c.xml", tmp_path / "tmp"
    tmp.mkdir()
    env = {**os.environ, **env, "TMPDIR": str(tmp)}  # the extracted FMU's folder goes here
    proc = _cli(["run", str(path), "-q", "-o", str(out), "--junit", str(junit)], env=env)
    return proc, out, junit, tmp


@pytest.mark.parametrize(("kind", "signum"), [("segv", signal.SIGSEGV), ("abort", signal.SIGABRT)])
def test_a_crashing_controller_fmu_is_reported(tmp_path, crash_fmu, crash_scenario, kind, signum):
    proc, out, junit, tmp = _crash_run(tmp_path, crash_fmu, crash_scenario, kind)
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == -signum
    name = signal.Signals(signum).name
    assert f"died of {name}" in err and "controller/fmu_adapter.py" in err, err
    topics, t_last = read_standard(out)
    (summary,) = topics["/summary"]
    assert summary["status"] == "crashed" and summary["checks"] == "not evaluated"
    (event,) = [e for e in topics["/events"] if e["kind"] == "error"]
    assert event["reason"] == "crashed" and event["signal"] == name
    assert 0.0 < t_last <= 0.6
    assert "<error" in junit.read_text()  # written before the run: it never got to rewrite it
    res = subprocess.run(EXOCOSIM + ["check", str(out)], cwd=PROJECT_ROOT, capture_output=True,
                         text=True)  # fmt: skip
    assert res.returncode == 2 and "status crashed" in res.stderr
    assert list(tmp.iterdir()) == []  # the extracted FMU removed by the recorder child


def _wait_for_marker(proc: subprocess.Popen, marker: str, timeout_s: float = 60.0) -> None:
    """Read the run's stderr until the test FMU says it reached its point."""
    t0 = time.monotonic()
    while marker not in (line := proc.stderr.readline()):
        assert line and time.monotonic() - t0 < timeout_s, line


@pytest.mark.long
def test_a_second_signal_ends_a_controller_stuck_in_do_step(tmp_path, crash_fmu, crash_scenario):
    proc, out, junit, tmp = _crash_run(tmp_path, crash_fmu, crash_scenario, "hang")
    try:
        _wait_for_marker(proc, "crash_shim: hang")
        os.killpg(proc.pid, signal.SIGINT)
        time.sleep(0.5)
        assert proc.poll() is None  # stuck: the first signal only asked to stop
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=30)  # the recorder child has finished the file before the exit
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130
    topics, _ = read_standard(out)
    assert topics["/summary"][0]["status"] == "interrupted"
    assert "forced exit" in topics["/summary"][0]["error"]


def test_a_signal_while_the_controller_fmu_steps(tmp_path, crash_fmu, crash_scenario):
    """The signal arrives while the master is in the FMU's C code (a 1 s doStep)."""
    proc, out, junit, tmp = _crash_run(tmp_path, crash_fmu, crash_scenario, "slow")
    try:
        _wait_for_marker(proc, "crash_shim: slow")
        os.killpg(proc.pid, signal.SIGTERM)
        proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 143
    summary = assert_interrupted(out, signal.SIGTERM)
    assert abs(summary["t_end_s"] - 0.601) < 1e-9  # the step it was in, then it stopped
    assert list(tmp.iterdir()) == []


@pytest.mark.long
def test_an_isolated_controller_that_crashes_fails_the_run_cleanly(
    tmp_path, crash_fmu, crash_scenario
):
    """controller.isolation: process: the FMU's segfault ends its own process; the run ends
    as failed, with its error event, summary and checks, and the CLI exits 2."""
    path, env = crash_scenario(tmp_path, crash_fmu, 0.6, "segv", 5.0)
    path.write_text(
        path.read_text().replace("controller:\n", "controller:\n  isolation: process\n")
    )
    out, junit = tmp_path / "i.mcap", tmp_path / "i.xml"
    res = subprocess.run(
        EXOCOSIM + ["run", str(path), "-q", "-o", str(out), "--junit", str(junit)],
        cwd=PROJECT_ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=120,
    )
    assert res.returncode == 2, res.stderr
    assert "its process died of SIGSEGV at t = 0.600 s" in res.stderr
    topics, _ = read_standard(out)
    (summary,) = topics["/summary"]
    assert summary["status"] == "failed" and abs(summary["t_end_s"] - 0.6) < 1e-9
    assert len(topics["/checks"]) == len(load_scenario(QUICK).checks)
    assert '<error message="t = 0.600 s' in junit.read_text()


def test_an_isolated_controller_gives_the_same_run(tmp_path):
    """The same records as the FMU in the simulation's process, bit for bit."""
    runs = []
    for isolation in ("none", "process"):
        text = QUICK.read_text().replace(
            "controller:\n", f"controller:\n  isolation: {isolation}\n"
        )
        sc = tmp_path / f"{isolation}.yaml"
        sc.write_text(text.replace("fmu: pd_trajectory", "fmu: pd_trajectory"))
        out = tmp_path / f"{isolation}.mcap"
        result = Master(load_scenario(sc).with_updates(duration_s=1.0), out).run(progress=False)
        assert result.status == "completed"
        runs.append(read_run(out))
    a, b = runs
    for topic in ("joints", "motors", "controller", "bus"):
        assert (a.topics[topic].values == b.topics[topic].values).all(), topic
