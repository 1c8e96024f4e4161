"""A mock mechanics component for master tests (libcosim's mock_slave idea).

Two independent hip pendulum joints (inertia, viscous damping, gravity-free) behind the
same ports as the LIPE rig, integrated with semi-implicit Euler: cheap and analytic enough
to test the master's wiring, failure handling and recording without Exudyn.
"""

import importlib.util
import math
from pathlib import Path

import pytest

from exocore.component import flat_size
from mechanics.lipe_rig import LipeTreadmillRig


class MockRig:
    name = "mechanics"
    # The same ports as the real rig: the master must not tell them apart.
    input_ports = LipeTreadmillRig.input_ports
    output_ports = LipeTreadmillRig.output_ports
    leg_length_m = 0.8
    hip_offset_rad = 0.2
    total_mass_kg = 83.0

    def __init__(
        self, inertia_kgm2: float = 9.0, damping: float = 2.0, fail_at_s: float | None = None
    ):
        self.inertia = inertia_kgm2
        self.damping = damping
        self.fail_at_s = fail_at_s
        self.u = [0.0] * flat_size(self.input_ports)
        self.y = [0.0] * flat_size(self.output_ports)
        self.terminated = False

    def initialize(self, t0: float) -> None:
        self.y[0] = self.y[1] = self.hip_offset_rad
        self.y[12] = self.y[13] = 400.0

    def step(self, t: float, h: float) -> None:
        if self.fail_at_s is not None and t >= self.fail_at_s:
            raise RuntimeError("mock solver failure")
        y = self.y
        for i in range(2):
            acc = (self.u[i] - self.damping * y[6 + i]) / self.inertia
            y[6 + i] += h * acc
            y[i] += h * y[6 + i]
        y[22] = 0.5 * self.inertia * (y[6] ** 2 + y[7] ** 2)
        if not math.isfinite(y[0]):
            raise RuntimeError("mock diverged")

    def terminate(self) -> None:
        self.terminated = True


@pytest.fixture
def mock_rig():
    return MockRig


@pytest.fixture
def two_joint_cycle_metrics():
    """The builder of a two-joint CycleMetrics (test_observers_compiled.py, which also runs
    as a plain script and so cannot use this fixture)."""
    path = Path(__file__).with_name("test_observers_compiled.py")
    spec = importlib.util.spec_from_file_location("exocosim_tests_observers", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.two_joint_cycle_metrics


# -- short LIPE runs for the result-file tools (test_report, test_export, test_foxglove) -------
LIPE_S = 6.0  # one gait cycle (the step start: wraps at 3.53, 5.56 s): /cycles has a record
POSE_INSTANTS_MS = (1000, 2500, 4000)  # recorded samples (100 Hz) where the poses are captured


@pytest.fixture(scope="session")
def lipe_runs(tmp_path_factory):
    """Two 6 s LIPE walks, generated once per session: pd_trajectory (with a belt-speed event
    at 2 s, so that events are marked) and adaptive_ilc.  Returns {"pd": path, "ilc": path,
    "poses": {t_ns: the mechanics' own link poses (Exudyn) at that recorded instant}}."""
    from cosim.master import Master
    from cosim.scenario import PROJECT_ROOT, EventSpec, load_scenario

    out = tmp_path_factory.mktemp("lipe_runs")
    scenarios = PROJECT_ROOT / "scenarios"
    pd = load_scenario(scenarios / "lipe_treadmill_quick.yaml")
    event = EventSpec(at_s=2.0, action="set_belt_speed", value=0.65)
    pd = pd.model_copy(update={"duration_s": LIPE_S, "events": (event,)})
    ilc = load_scenario(scenarios / "lipe_treadmill_ilc.yaml")
    ilc = ilc.model_copy(update={"duration_s": LIPE_S})
    poses = {}
    master = Master(pd, out / "pd.mcap")

    def capture(t_next: float) -> None:
        ms = round(t_next * 1e3)
        if ms in POSE_INSTANTS_MS:
            poses[ms * 1_000_000] = master.mech.link_poses_exudyn()

    master.step_hooks.append(capture)
    master.run(progress=False)
    Master(ilc, out / "ilc.mcap").run(progress=False)
    return {"pd": out / "pd.mcap", "ilc": out / "ilc.mcap", "poses": poses}


def standard_read(path):
    """A result file read with the ``mcap`` package's standard reader and decoders only
    (protobuf through mcap-protobuf-support, JSON as JSON): (channels by topic,
    {topic: [(log_time, decoded message or JSON dict)]}, metadata by name)."""
    import json

    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    out: dict[str, list] = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        channels = {c.topic: (c, summary.schemas.get(c.schema_id)) for c in
                    summary.channels.values()}  # fmt: skip
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        for _, channel, message in reader.iter_messages():
            if channel.message_encoding == "json":
                out.setdefault(channel.topic, []).append(
                    (message.log_time, json.loads(message.data))
                )
        f.seek(0)
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        protobuf = [t for t, (c, _) in channels.items() if c.message_encoding == "protobuf"]
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=protobuf):
            out.setdefault(channel.topic, []).append((message.log_time, decoded))
    return channels, out, metadata


@pytest.fixture(scope="session")
def standard():
    """:func:`standard_read` (cached per path) and :func:`standard_signal`."""
    cache = {}

    class Std:
        @staticmethod
        def read(path):
            if path not in cache:
                cache[path] = standard_read(path)
            return cache[path]

        @staticmethod
        def signal(path, topic, name):
            import numpy as np

            msgs = Std.read(path)[1][topic]
            return (np.array([m.t_s for _, m in msgs]),
                    np.array([getattr(m, name) for _, m in msgs], dtype=float))  # fmt: skip

    return Std
