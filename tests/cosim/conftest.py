"""A mock mechanics component for master tests (libcosim's mock_slave idea).

Two independent hip pendulum joints (inertia, viscous damping, gravity-free) behind the
same ports as the LIPE rig, integrated with semi-implicit Euler: cheap and analytic enough
to test the master's wiring, failure handling and recording without Exudyn.
"""

import math

import pytest

import cosim.cycle_metrics as cm
from cosim.component import flat_size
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
    """A builder of CycleMetrics for joints "a", "b" and feet "l", "r" reading the lists of
    ``sig`` (keys phase, tau, p, e, q, qr, v, fn, cop; index 0 / 1 per joint or foot).  Built
    when called, so a test that switches ``cosim.cycle_metrics._c`` gets that path."""

    def build(sig: dict) -> cm.CycleMetrics:
        return cm.CycleMetrics(
            ("a", "b"),
            phase=(sig["phase"], 0),
            tau=[(sig["tau"], 0), (sig["tau"], 1)],
            power=[(sig["p"], 0), (sig["p"], 1)],
            e_batt=(sig["e"], 0),
            q=[(sig["q"], 0), (sig["q"], 1)],
            q_ref=[(sig["qr"], 0), (sig["qr"], 1)],
            speed=(sig["v"], 0),
            feet=[((sig["fn"], 0), (sig["cop"], 0)), ((sig["fn"], 1), (sig["cop"], 1))],
            foot_labels=("l", "r"),
        )

    return build
