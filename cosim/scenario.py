"""Scenario files: YAML -> validated, frozen objects (libcosim's scenario_parser idea).

A scenario is the user's main input.  It is parsed and validated completely before anything
runs; every problem of a file is reported at once, each naming the file, the key path and
what was expected.  Relative paths inside a scenario (controller FMU, result file) are
resolved against the scenario file's folder; result paths beginning with ``results/`` are
resolved against the project root so that shipped scenarios write where the README says.

Top-level keys (see ``scenarios/lipe_treadmill_quick.yaml`` for a commented example):
``name``, ``description``, ``device``, ``dummy`` (or ``wearer``), ``controller``, ``gait``,
``duration_s``, ``step_s``, ``seed``, ``recording``, ``can``, ``electrical``, ``events``,
``checks``, ``stop_on_cutoff``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from cosim.devices import DEVICES as DEVICE_PRESETS
from cosim.errors import ConfigError

PROJECT_ROOT = Path(__file__).resolve().parents[1]
DEVICES = tuple(DEVICE_PRESETS)  # cosim/devices.py


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class DummySpec(_Strict):
    """Test dummy (or wearer) worn by the device; segments from Winter's tables."""

    mass_kg: Annotated[float, Field(ge=50.0, le=100.0)] = 70.0  # LIPE rig: 50-100 kg, 70 set
    # body height for Winter's segment lengths where the device model uses it (MHLRR: the
    # wearer's leg; default 1.65 m); the LIPE rig derives it from its leg length
    height_m: Annotated[float, Field(ge=1.2, le=2.1)] | None = None


class ControllerSpecYaml(_Strict):
    """Gait controller FMU: a shipped name (e.g. ``pd_trajectory``) or a path to an .fmu."""

    fmu: str
    parameters: dict[str, float | int] = Field(default_factory=dict)
    mode: int = 1  # initial value of the FMU's ``mode`` input (1 = walk)


class GaitSpec(_Strict):
    speed_mps: Annotated[float, Field(ge=0.0, le=1.5)] = 0.6
    cadence_spm: Annotated[float, Field(gt=20.0, le=160.0)] = 80.0
    stance_fraction: Annotated[float, Field(gt=0.3, lt=0.9)] = 0.6
    ramp_s: Annotated[float, Field(ge=0.0)] = 3.0


class RecordingSpec(_Strict):
    path: str | None = None  # default results/<name>.mcap
    rate_hz: Annotated[float, Field(gt=0.0)] = 100.0
    chunk_size_bytes: Annotated[int, Field(ge=4096)] = 1 << 20
    # CAN frames on the /can topic: "off", "all", or "faults" (only within fault_window_s
    # of each can.faults rule's window)
    can_frames: Literal["off", "all", "faults"] = "off"
    fault_window_s: Annotated[float, Field(ge=0.0)] = 0.1


class CanFaultSpec(_Strict):
    """A fault injection rule (cosim/can_faults.py)."""

    kind: Literal["drop", "delay", "corrupt", "babble"]
    ids: tuple[int, ...] = ()  # arbitration ids (YAML accepts 0x201); empty: every frame
    from_s: Annotated[float, Field(ge=0.0)] = 0.0
    until_s: Annotated[float, Field(gt=0.0)] | None = None
    probability: Annotated[float, Field(ge=0.0, le=1.0)] = 1.0
    delay_s: Annotated[float, Field(ge=0.0)] = 0.0
    period_s: Annotated[float, Field(ge=0.0)] = 0.0  # babble: one frame every period_s
    bus: str | None = None  # the bus it hits (a name of can.buses, or can0); None: every bus

    @model_validator(mode="after")
    def _consistent(self) -> CanFaultSpec:
        if self.kind == "delay" and self.delay_s <= 0.0:
            raise ValueError("a delay fault needs delay_s > 0")
        if self.kind == "babble" and (len(self.ids) != 1 or self.period_s <= 0.0):
            raise ValueError("a babble fault needs one id in ids and period_s > 0")
        if self.until_s is not None and self.until_s <= self.from_s:
            raise ValueError("until_s must be after from_s")
        return self


class CanBusSpec(_Strict):
    """One bus of a multi-bus layout (``can.buses``), e.g. one per leg."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_]+$")]
    drives: tuple[Annotated[int, Field(ge=1)], ...]  # drive nodes on it (DBC node n, 1-based)
    # arbitration (nominal) bit rate; None: can.bitrate_bps
    bitrate_bps: Annotated[int, Field(ge=10_000, le=1_000_000)] | None = None
    # CAN FD: data-phase bit rate; every frame on this bus is then sent as CAN FD with bit
    # rate switch (same payload).  None: classic CAN.
    data_bitrate_bps: Annotated[int, Field(ge=10_000, le=10_000_000)] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> CanBusSpec:
        if not self.drives:
            raise ValueError(f"bus {self.name}: needs at least one drive")
        if len(set(self.drives)) != len(self.drives):
            raise ValueError(f"bus {self.name}: a drive is listed twice")
        return self


class CanSpec(_Strict):
    bitrate_bps: Annotated[int, Field(ge=10_000, le=1_000_000)] = 1_000_000
    sample_offset_s: Annotated[float, Field(gt=0.0)] = 0.0004
    command_timeout_s: Annotated[float, Field(gt=0.0)] = 0.01
    # every delivered frame to a python-can log file (.asc, .blf, .csv, .log, .trc);
    # relative paths as recording.path
    log_path: str | None = None
    faults: tuple[CanFaultSpec, ...] = ()
    # drive reaction to a command timeout: "zero" torque (disable) or "hold" the last setpoint
    command_timeout_policy: Literal["zero", "hold"] = "zero"
    # main board: no feedback from a drive for this long -> fault state, drives disabled
    feedback_timeout_s: Annotated[float, Field(gt=0.0)] = 0.01
    # bus scheduler (cosim/can_bus.py): "fast" replays the cached schedule of a repeating
    # traffic pattern and falls back to "exact" bit-level arbitration for anything else; both
    # deliver identical frames at identical times (tests/cosim/test_can_modes.py), so fast is
    # the default and exact is there to cross-check
    fidelity: Literal["exact", "fast"] = "fast"
    # several buses (cosim/master.py): each with its drives, the controller on all of them
    # (a SYNC per bus).  Empty: one bus "can0" at bitrate_bps with every drive.
    buses: tuple[CanBusSpec, ...] = ()
    # drive protocol: "native" = the device's DBC frames (cosim/can_nodes.py); "cia402" =
    # CANopen CiA 402 drives (cosim/cia402.py: NMT, SYNC-driven PDOs, power state machine,
    # EMCY; torque applied one cycle later; needs sample_offset_s after the last TPDO, e.g.
    # >= 0.6 ms for 2 drives on a 1 Mbit/s bus).  command_timeout_s -> RPDO deadline 1400h:05
    # (whole ms); command_timeout_policy zero -> 6007h = 1 (fault + EMCY, the main board
    # resets the fault once commands get through again), hold -> 6007h = 0 (no action).
    profile: Literal["native", "cia402"] = "native"

    @model_validator(mode="after")
    def _layout(self) -> CanSpec:
        names = [b.name for b in self.buses] or ["can0"]
        problems = []
        if len(set(names)) != len(names):
            problems.append(f"bus names must be unique, got {names}")
        drives = [d for b in self.buses for d in b.drives]
        twice = sorted({d for d in drives if drives.count(d) > 1})
        if twice:
            problems.append(f"drive(s) {twice} are on more than one bus")
        for b in self.buses:
            nominal = b.bitrate_bps or self.bitrate_bps
            if b.data_bitrate_bps is not None and b.data_bitrate_bps < nominal:
                problems.append(
                    f"bus {b.name}: data_bitrate_bps ({b.data_bitrate_bps}) is below the "
                    f"arbitration bit rate ({nominal})"
                )
        if self.profile == "cia402":
            ms = self.command_timeout_s * 1e3
            if not 1 <= round(ms) <= 0xFFFF or abs(ms - round(ms)) > 1e-9:
                problems.append(
                    f"profile cia402: command_timeout_s ({self.command_timeout_s}) must be a "
                    "whole number of milliseconds, 0.001..65.535 s (RPDO deadline 1400h:05)"
                )
        unknown = sorted({f.bus for f in self.faults if f.bus is not None} - set(names))
        if unknown:
            problems.append(f"faults name unknown bus(es) {unknown} (buses: {names})")
        if problems:
            raise ValueError("; ".join(problems))
        return self


class ElectricalSpec(_Strict):
    ambient_degC: Annotated[float, Field(ge=-20.0, le=60.0)] = 25.0
    initial_soc: Annotated[float, Field(ge=0.0, le=1.0)] = 1.0
    # Harmonic drive flexspline compliance with the rotor as its own inertia
    # (electrical/gear_compliance.py); needs step_s <= 2 ms.
    gear_compliance: bool = False


class EnduranceSpec(_Strict):
    """Accelerated endurance (cosim/endurance.py): ``cycle_averaged`` jumps the slow states
    (SOC, temperatures, ...) over many gait cycles between full-fidelity cycles."""

    mode: Literal["full", "cycle_averaged"] = "full"
    soc_tolerance: Annotated[float, Field(gt=0.0)] = 0.001  # local SOC error per jump
    temperature_tolerance_K: Annotated[float, Field(gt=0.0)] = 0.2  # local, per jump
    settle_s: Annotated[float, Field(ge=0.0)] | None = None  # default: ramp_s + 4 strides
    window_cycles: Annotated[int, Field(ge=1)] = 1  # strides per averaging window
    first_jump_s: Annotated[float, Field(gt=0.0)] = 60.0
    max_jump_s: Annotated[float, Field(gt=0.0)] = 1800.0
    cutoff_margin_V: Annotated[float, Field(ge=0.0)] = 0.05  # pack volts kept above cutoff
    events: Literal["refuse", "no_jump_across"] = "refuse"


class EventSpec(_Strict):
    """A scenario event that fires once at ``at_s`` (simulated time; events take effect from
    the step after it) -- or, with ``at_phase``, at the first step from ``at_s`` on in which
    the controller's gait ``phase`` output (0..1 per gait cycle) reaches ``at_phase``.
    ``push``: a force pulse of ``force_N`` (x forward, y left, z up [N], world frame) on the
    device's trunk / waist for ``duration_s``, for devices whose mechanics has a ``push``
    input."""

    at_s: Annotated[float, Field(ge=0.0)]
    at_phase: Annotated[float, Field(ge=0.0, lt=1.0)] | None = None
    action: Literal["set_belt_speed", "set_mode", "set_parameter", "push"]
    value: float | None = None  # every action but push
    # set_parameter: the name of a tunable parameter of the controller FMU
    parameter: str | None = None
    # push: the force vector and the pulse length
    force_N: tuple[float, float, float] | None = None
    duration_s: Annotated[float, Field(gt=0.0)] | None = None

    @model_validator(mode="after")
    def _fields_of_the_action(self) -> EventSpec:
        if (self.action == "set_parameter") != (self.parameter is not None):
            raise ValueError(
                "give `parameter` (a tunable controller parameter) with action set_parameter, "
                "and only with it"
            )
        push = self.action == "push"
        if push != (self.force_N is not None) or push != (self.duration_s is not None):
            raise ValueError(
                "give `force_N: [x, y, z]` (N) and `duration_s` with action push, and only with it"
            )
        if push == (self.value is not None):
            raise ValueError(
                "a push takes no `value` (use force_N)"
                if push
                else f"action {self.action} needs a `value`"
            )
        return self


class CheckSpec(_Strict):
    """A limit on a recorded signal, evaluated online at full rate.

    ``signal`` is ``group.field`` (e.g. ``battery.soc``) or ``group.port`` covering every
    element of a vector port (e.g. ``joints.tau_joint`` = both hips).  ``reduce`` turns the
    time series into one number; ``min`` / ``max`` bound it.
    """

    name: str
    signal: Annotated[str, Field(pattern=r"^[a-z_]+\.[A-Za-z0-9_]+$")]
    reduce: Literal["final", "min", "max", "max_abs", "mean"]
    min: float | None = None
    max: float | None = None
    after_s: Annotated[float, Field(ge=0.0)] = 0.0  # ignore the start-up transient
    # "warn": reported (WARN) but does not fail the run, e.g. the IEC 60601-1 41 C skin limit
    severity: Literal["fail", "warn"] = "fail"

    @model_validator(mode="after")
    def _has_limit(self) -> CheckSpec:
        if self.min is None and self.max is None:
            raise ValueError("a check needs `min`, `max` or both")
        return self


class Scenario(_Strict):
    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    device: Literal[DEVICES]  # type: ignore[valid-type]
    dummy: DummySpec | None = None
    wearer: DummySpec | None = None  # the same section for a person (set one of the two)
    controller: ControllerSpecYaml
    gait: GaitSpec = GaitSpec()
    duration_s: Annotated[float, Field(gt=0.0)]
    step_s: Annotated[float, Field(gt=0.0, le=0.01)] = 0.001
    seed: int = 0
    recording: RecordingSpec = RecordingSpec()
    can: CanSpec = CanSpec()
    electrical: ElectricalSpec = ElectricalSpec()
    events: tuple[EventSpec, ...] = ()
    checks: tuple[CheckSpec, ...] = ()
    stop_on_cutoff: bool = True  # end the run when the battery reaches its cutoff voltage
    endurance: EnduranceSpec = EnduranceSpec()

    # Filled in by load_scenario (not YAML keys).
    source_path: Path | None = Field(default=None, exclude=True)
    source_text: str = Field(default="", exclude=True)

    @field_validator("step_s")
    @classmethod
    def _step_whole_us(cls, v: float) -> float:
        if abs(v * 1e6 - round(v * 1e6)) > 1e-6:
            raise ValueError("step_s must be a whole number of microseconds")
        return v

    @property
    def body(self) -> DummySpec:
        """The test dummy or wearer (``dummy:`` or ``wearer:``; defaults if neither)."""
        return self.wearer or self.dummy or DummySpec()

    @model_validator(mode="after")
    def _consistent(self) -> Scenario:
        problems = []
        if self.dummy is not None and self.wearer is not None:
            problems.append("give `dummy` (a test dummy) or `wearer` (a person), not both")
        if self.endurance.mode == "cycle_averaged" and self.can.faults:
            problems.append(
                "endurance.mode cycle_averaged needs a periodic scenario, but can.faults has "
                f"{len(self.can.faults)} rule(s): run the fault study in full fidelity "
                "(endurance.mode: full)"
            )
        if self.endurance.mode == "cycle_averaged" and self.events:
            if self.endurance.events == "refuse":
                problems.append(
                    "endurance.mode cycle_averaged needs a periodic scenario, but `events` "
                    f"has {len(self.events)} (at "
                    + ", ".join(f"{e.at_s:g} s" for e in self.events)
                    + "): remove them, or set endurance.events: no_jump_across (jumps then "
                    "stop a gait cycle before each event)"
                )
        if self.electrical.gear_compliance and self.step_s > 0.002:
            problems.append(
                f"electrical.gear_compliance needs step_s <= 0.002 (got {self.step_s}): the "
                f"flexspline against the leg is a ~25 Hz mode that the explicit coupling only "
                f"resolves with short steps (electrical/gear_compliance.py)"
            )
        if self.can.sample_offset_s >= self.step_s:
            problems.append(
                f"can.sample_offset_s ({self.can.sample_offset_s}) must be below step_s "
                f"({self.step_s}): the controller samples inside the step"
            )
        if self.recording.rate_hz * self.step_s > 1.0 + 1e-9:
            problems.append(
                f"recording.rate_hz ({self.recording.rate_hz}) exceeds the step rate "
                f"1/step_s = {1 / self.step_s:g} Hz"
            )
        names = [c.name for c in self.checks]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            problems.append(f"check names must be unique, repeated: {', '.join(dup)}")
        if problems:
            raise ValueError("; ".join(problems))
        return self

    # -- derived values ---------------------------------------------------------------
    @property
    def step_ns(self) -> int:
        return round(self.step_s * 1e9)

    @property
    def n_steps(self) -> int:
        return round(self.duration_s / self.step_s)

    @property
    def record_every(self) -> int:
        """Record one sample every this many steps."""
        return max(1, round(1.0 / (self.recording.rate_hz * self.step_s)))

    def result_path(self, override: str | Path | None = None) -> Path:
        p = Path(override) if override else Path(self.recording.path or f"results/{self.name}.mcap")
        if p.is_absolute() or override:
            return p
        if p.parts and p.parts[0] == "results":
            return PROJECT_ROOT / p
        base = self.source_path.parent if self.source_path else Path.cwd()
        return base / p

    def can_log_path(self, override: str | Path | None = None) -> Path | None:
        """Where the CAN log goes (None: no log); resolved like :meth:`result_path`."""
        ref = override or self.can.log_path
        if ref is None:
            return None
        p = Path(ref)
        if p.is_absolute() or override:
            return p
        if p.parts and p.parts[0] == "results":
            return PROJECT_ROOT / p
        return (self.source_path.parent if self.source_path else Path.cwd()) / p

    def controller_fmu_reference(self) -> tuple[str, Path | None]:
        """('shipped', None) for a shipped name, ('path', resolved path) otherwise."""
        ref = self.controller.fmu
        if "/" not in ref and not ref.endswith(".fmu"):
            return "shipped", None
        p = Path(ref)
        if not p.is_absolute():
            p = (self.source_path.parent if self.source_path else Path.cwd()) / p
        return "path", p


def _format_loc(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _explain(err: dict) -> str:
    kind = err["type"]
    msg = err["msg"]
    if kind == "extra_forbidden":
        return "unknown key (remove it or check its spelling)"
    if kind == "missing":
        return "required key is missing"
    if kind == "literal_error":
        return msg.replace("Input should be", "expected")
    msg = msg.removeprefix("Value error, ")
    inp = err.get("input")
    shown = repr(inp) if inp is not None and not isinstance(inp, dict) else ""
    return msg + (f" (got {shown})" if shown and len(shown) < 60 else "")


def _line_of(root: yaml.Node | None, loc: tuple) -> int | None:
    """1-based line of the YAML node at key path ``loc`` (deepest existing node)."""
    node, line = root, None
    for part in loc:
        if node is None:
            break
        line = node.start_mark.line + 1
        if isinstance(node, yaml.MappingNode):
            match = [(k, v) for k, v in node.value if getattr(k, "value", None) == str(part)]
            if not match:
                break
            key, node = match[0]
            line = key.start_mark.line + 1
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int):
            node = node.value[part] if part < len(node.value) else None
        else:
            break
    return line


def parse_scenario(text: str, path: Path | str = "<string>") -> Scenario:
    """Validate scenario YAML text; raise ConfigError listing every problem."""
    path = Path(path)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from err
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a scenario must be a YAML mapping of keys (got {type(data)})")
    try:
        sc = Scenario.model_validate(data)
    except ValidationError as err:
        root = yaml.compose(text)
        lines = [f"{path}: {len(err.errors())} problem(s):"]
        for e in err.errors():
            loc = tuple(p for p in e["loc"] if p not in ("function-after",))
            line = _line_of(root, loc)
            where = f" (line {line})" if line else ""
            lines.append(f"  - {_format_loc(loc)}{where}: {_explain(e)}")
        raise ConfigError("\n".join(lines)) from None
    return sc.model_copy(update={"source_path": path.resolve(), "source_text": text})


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(
            f"{path}: scenario file not found "
            f"(shipped scenarios are in {PROJECT_ROOT / 'scenarios'})"
        )
    return parse_scenario(path.read_text(encoding="utf-8"), path)
