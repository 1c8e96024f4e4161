"""Exudyn model of the LIPE treadmill endurance rig (sagittal plane, 2D).

The rig (docs/reference.md, "LIPE ... Endurance test rig"): a passive 70 kg dummy with the DOFs
of human lower limbs wears the ~13 kg LIPE exoskeleton, tilted forward ~12 deg and fixed on
a shelf over a treadmill so that the footboards stay on the belt; walking at 0.6 m/s.

Bodies (redundant coordinates: ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` per segment,
joined by ``ObjectJointRevolute2D``; docs/design.md: 3-4x faster than ``ObjectKinematicTree``)
- pelvis/trunk: dummy HAT (Winter 0.678 M) + exo pelvis part + both hip actuators
  (1.81 kg each, docs/reference.md).  The shelf holds the pelvis at a fixed x and a fixed 12 deg
  forward tilt, so the pelvis is a pure vertical translation: one ``Node1D`` with an
  ``ObjectMass1D`` moving along y.  Its rotational inertia and COM offset then do not enter
  the dynamics (exact for a body that cannot rotate); the COM height only enters the
  potential energy output.
- per leg: thigh, shank, foot = Winter segments (``mechanics.winter``) + exoskeleton links
  (mass split in ``lipe.yaml``, an estimate); body nodes sit at the segment COMs.

Fixture (decision, documented in ``lipe.yaml``): a vertical linear guide carries the
pelvis.  A soft preloaded spring-damper (2 kN/m) on the guide carries
``support_fraction`` (0.75) of the total weight in the standing posture, so the belt carries
25 %: 203.6 N standing for the 70 kg dummy (83 kg with LIPE).  Walking with the test PD the
belt load is 182 N on average, single-stance median 156 N (5-95 %: 99-269 N), heel-strike
peaks up to 0.8 kN; the spring's low rate keeps the load nearly constant over the 3.5 cm
inverted-pendulum motion of the hip.  Hard travel stops (-5 / +5 cm) stand for the guide's
end of travel; normal walking does not touch them, they catch a knee collapse.  Measured:
with 30-40 % weight support the passive knees collapsed in the start-up ramp for most PD
gains (the swing foot cannot be unloaded while both feet are glued to the belt); with 75 %
the rig walks for kp/kd = 350/50 ... 1500/150 N m/rad, N m s/rad except 1000/150.

Hips: revolute joints; the input torque acts on the thigh rotation coordinate (flexion
positive = counter-clockwise, x forward, y up) and the equal and opposite torque on the
pelvis is carried by the shelf (the pelvis has no rotational DOF).  The motor rotor and wave
generator inertia reflected through the 160:1 gear ((3060 g cm^2 + 0.193e-4 kg m^2) * 160^2 =
8.33 kg m^2, EC 90 flat and CSG-20 data via docs/reference.md) rotates with the thigh
*relative to the pelvis*: rotor angle = N (theta_thigh
- theta_pelvis), kinetic energy J N^2 (omega_thigh - omega_pelvis)^2 / 2.  The pelvis does
not rotate, so this equals a pure rotational inertia J N^2 added to the thigh, which is how it
is modelled (exact for this planar rig; no gyroscopic terms in 2D).

Knees (LIPE: passive, locked in stance by a knee-ankle wire linkage that unlocks when ankle
dorsiflexion exceeds 10 deg): a rotational spring-damper whose stiffness switches between a
stiff "locked" value (1e4 N m/rad around the angle where the lock engaged) and a free
value with a mild extension spring (the four-bar's gas spring), plus stiff end stops at
0 and 120 deg.  The switching rule (``KneeLatch``) is evaluated once per macro step from the
state at the start of the step:
- release when ankle dorsiflexion > 10 deg AND the pawl is not loaded in flexion
  (lock torque < ``pawl_release_torque_Nm``): a loaded pawl cannot be pulled out by the
  wire.  In terminal stance the ground force passes in front of the knee (hyperextension
  moment, pawl unloaded) and the lock releases; while the belt drags both straight legs
  back during start-up the knee carries a flexion moment and stays locked (measured: without
  this condition both knees released together and the dummy sat down).
- re-engage with the wire slack (dorsiflexion < 10 - 3 deg hysteresis) either at the end of
  swing, when the knee has flexed > 10 deg since the release and is back near full
  extension (< 2 deg), or at heel strike (foot unloaded < 1 N, then loaded > 20 N) if the
  knee is within 8 deg of full extension (the pawl's catch window; measured: with 2 deg a
  landing on a slightly flexed knee could leave the stance knee free and the dummy knelt).
  The lock engages at the current angle (no jump in the spring force).
Simplification: a latch state machine in Python instead of the wire, pawl and four-bar
geometry; the lock is a stiff spring, not a rigid constraint.

Ankles: spiral return springs (neutral 0 deg, stiffness an estimate) with end stops at
30 deg plantar / 15 deg dorsal flexion (docs/reference.md ROM).

Feet: heel and ball-of-foot contact spheres against the treadmill belt
(``mechanics.contact``); the belt speed enters only the friction law.

Angles (outputs ``q``/``qd``, order hip_l, hip_r, knee_l, knee_r, ankle_l, ankle_r; flexion
and dorsiflexion positive): hip = theta_thigh - theta_pelvis (theta_pelvis = -tilt),
knee = theta_thigh - theta_shank, ankle = theta_foot - theta_shank; 0 in the upright
posture (legs straight and vertical, feet flat, pelvis tilt removed).

Stepping (docs/design.md pitfalls; mechanics/stepping.py): built once, ``InitializeSolver`` once,
one implicit generalized-alpha step of 1 ms per ``step()`` with ``solver.it.endTime`` set
and the clock re-anchored to k*h; the per-call Jacobian request is cleared in a pre-step
function and a new Jacobian is computed only when the previous step needed more than
``jacobian_update_iterations`` Newton iterations or a knee lock switched; joint torques are
load parameters.  ``initialize`` settles the standing posture for 0.5 s (torques 0, belt 0)
and restarts from rest there; with ``start_legs_rad`` (the scenario's ``gait.start: step``,
cosim/devices.py) it settles the step the controller's gait starts with instead: each leg
straight at its angle, knees locked, the front foot flat, the rear foot on its ball at the
ankle's dorsal stop (``_step_pose``; docs/decisions.md, "The rig's gait"); a leg flagged in
``start_free_knees`` (one the gait starts in its swing) has its lock released after the
settling, as its terminal stance would have released it.

Speed (measured on this 2-core machine, 300 s walk with the test PD, ``time.perf_counter``
around each ``step()``): 100 us per step, real-time factor 10 (75-140 us depending on
machine load); ~3 Newton iterations and 0.26 Jacobians per step; about 20 us of a step is
the Python output pass.  Choices measured: native sphere contact instead of a Python
contact user function (four no-op Python user-function connectors alone cost +25-30 us per
step); Newton relative tolerance 1e-5 instead of 1e-8 (-35 % solver time, joint angles
within 0.8 deg after 12 s); dense linear solver (EigenSparse +15 %).

Hip torques: the reflected rotor inertia dominates the swing (a PD that tracks
``gait_reference`` tightly needs J * max|q_ref''| = 7.9 kg m^2 * 19.1 rad/s^2 = 150 N m).
With kp/kd = 800/60 the rig walks with hip torques up to 187 N m; kp/kd = 350/50 keeps them
below the 120 N m repeated peak of the harmonic drive (113.5 N m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import exudyn as exu
from exudyn.itemInterface import (
    LoadCoordinate,
    MarkerBodyPosition,
    MarkerNodeCoordinate,
    Node1D,
    NodeGenericData,
    NodePointGround,
    NodeRigidBody2D,
    ObjectConnectorCoordinateSpringDamperExt,
    ObjectJointRevolute2D,
    ObjectMass1D,
    ObjectRigidBody2D,
)

from exocore.component import Port
from exocore.errors import ConfigError, InitError, StepError
from exocore.units import DEG
from mechanics.contact import BeltContactParams, Treadmill
from mechanics.device_yaml import read_device_yaml, section, section_dataclass
from mechanics.links import BODY, EXO, Link, node_poses, planar_poses
from mechanics.segments import Body as _Body
from mechanics.segments import foot_with_plate, with_link
from mechanics.stepping import SolverParams, StepSolver
from mechanics.winter import height_for_leg_length, winter_body

G_MPS2 = 9.81
DEFAULT_YAML = Path(__file__).with_name("devices") / "lipe.yaml"
#: EC 90 flat rotor 3060 g cm^2 + the CSG-20 wave generator 0.193e-4 kg m^2 (docs/reference.md)
#: through the 160:1 harmonic drive; cosim/devices.py passes the electrical parts' value
REFLECTED_INERTIA_KGM2 = 8.32768  # (3060e-7 + 0.193e-4) * 160^2


# --------------------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ExoMassParams:
    """LIPE exoskeleton mass split (total ~13 kg, docs/reference.md; split = estimate)."""

    pelvis_kg: float = 3.58  # frame, back plate, battery, electronics
    hip_actuator_kg: float = 1.81  # each, at the hip joint (docs/reference.md)
    thigh_kg: float = 1.2  # each: thigh bar, cuff, IMU
    shank_kg: float = 1.1  # each: four-bar knee, gas spring, wire linkage, cuff
    foot_kg: float = 0.6  # each: footboard, ankle springs, load cell
    thigh_com_fraction: float = 0.40  # of thigh length from the hip
    shank_com_fraction: float = 0.35  # of shank length from the knee
    pelvis_com_height_m: float = 0.15  # exo pelvis part COM above the hip

    @property
    def total_kg(self) -> float:
        return self.pelvis_kg + 2.0 * (
            self.hip_actuator_kg + self.thigh_kg + self.shank_kg + self.foot_kg
        )


@dataclass(frozen=True)
class FixtureParams:
    """Shelf: pelvis tilt, vertical guide with a preloaded weight-support spring."""

    tilt_deg: float = 12.0
    support_fraction: float = 0.75  # of total weight carried in standing
    stiffness_N_per_m: float = 2000.0
    damping_Ns_per_m: float = 300.0
    travel_down_m: float = 0.05
    travel_up_m: float = 0.05
    stop_stiffness_N_per_m: float = 1.0e5
    stop_damping_Ns_per_m: float = 2.0e3


@dataclass(frozen=True)
class KneeParams:
    """Passive LIPE knee: lock spring, free gas-spring, end stops and latch rule."""

    locked_stiffness_Nm_per_rad: float = 1.0e4
    locked_damping_Nms_per_rad: float = 30.0
    free_stiffness_Nm_per_rad: float = 10.0
    free_damping_Nms_per_rad: float = 1.0
    unlock_dorsiflexion_deg: float = 10.0
    relock_hysteresis_deg: float = 3.0
    relock_flexion_deg: float = 2.0
    heel_strike_relock_flexion_deg: float = 8.0
    arm_flexion_deg: float = 10.0
    pawl_release_torque_Nm: float = 2.0
    foot_loaded_N: float = 20.0
    foot_unloaded_N: float = 1.0
    min_deg: float = 0.0
    max_deg: float = 120.0
    stop_stiffness_Nm_per_rad: float = 1.0e4
    stop_damping_Nms_per_rad: float = 30.0


@dataclass(frozen=True)
class AnkleParams:
    """Passive ankle: spiral return spring (neutral 0) and ROM end stops."""

    stiffness_Nm_per_rad: float = 20.0
    damping_Nms_per_rad: float = 0.5
    plantar_deg: float = 30.0
    dorsal_deg: float = 15.0
    stop_stiffness_Nm_per_rad: float = 3.0e3
    stop_damping_Nms_per_rad: float = 10.0


@dataclass(frozen=True)
class LipeRigParams:
    """All parameters of the LIPE treadmill rig model (see ``mechanics/devices/lipe.yaml``)."""

    dummy_mass_kg: float = 70.0
    leg_length_m: float = 0.80  # hip to ankle; Winter H = L / 0.491
    reflected_inertia_kgm2: float = REFLECTED_INERTIA_KGM2
    exo: ExoMassParams = field(default_factory=ExoMassParams)
    fixture: FixtureParams = field(default_factory=FixtureParams)
    knee: KneeParams = field(default_factory=KneeParams)
    ankle: AnkleParams = field(default_factory=AnkleParams)
    contact: BeltContactParams = field(default_factory=BeltContactParams)
    solver: SolverParams = field(default_factory=SolverParams)

    def __post_init__(self) -> None:
        problems = _validate(self)
        if problems:
            raise ValueError("; ".join(problems))

    @property
    def total_mass_kg(self) -> float:
        return self.dummy_mass_kg + self.exo.total_kg

    @classmethod
    def from_yaml(cls, path: str | Path = DEFAULT_YAML, dummy_mass_kg: float = 70.0):
        """Read a device file; every leaf is ``{value: number, source: text}``."""
        return _params_from_yaml(Path(path), dummy_mass_kg)


def _validate(p: LipeRigParams) -> list[str]:
    out = []
    if not 50.0 <= p.dummy_mass_kg <= 100.0:
        out.append(f"dummy_mass_kg={p.dummy_mass_kg} outside the rig's 50-100 kg range")
    if not 0.6 <= p.leg_length_m <= 1.0:
        out.append(f"leg_length_m={p.leg_length_m} outside 0.6-1.0 m")
    if p.reflected_inertia_kgm2 < 0.0:
        out.append("reflected_inertia_kgm2 must be >= 0")
    for sec in (p.exo, p.fixture, p.knee, p.ankle, p.contact, p.solver):
        for f in fields(sec):
            v = getattr(sec, f.name)
            if not math.isfinite(v):
                out.append(f"{f.name} must be finite")
            elif v < 0.0:
                out.append(f"{f.name}={v} must be >= 0")
    if not 0.0 <= p.fixture.support_fraction < 1.0:
        out.append("fixture.support_fraction must be in [0, 1)")
    if p.knee.relock_hysteresis_deg >= p.knee.unlock_dorsiflexion_deg:
        out.append("knee.relock_hysteresis_deg must be below unlock_dorsiflexion_deg")
    if not 0.0 < p.solver.spectral_radius <= 1.0:
        out.append("solver.spectral_radius must be in (0, 1]")
    for name in ("stiffness_N_per_m", "sphere_radius_m", "belt_radius_m"):
        if getattr(p.contact, name) <= 0.0:
            out.append(f"contact.{name} must be > 0")
    return out


_YAML_SECTIONS = {
    "exoskeleton": ("exo", ExoMassParams),
    "fixture": ("fixture", FixtureParams),
    "knee": ("knee", KneeParams),
    "ankle": ("ankle", AnkleParams),
    "contact": ("contact", BeltContactParams),
    "solver": ("solver", SolverParams),
}
_YAML_TOP = {"dummy": ("leg_length_m",), "hip_actuator": ("reflected_inertia_kgm2",)}


def _params_from_yaml(file: Path, dummy_mass_kg: float) -> LipeRigParams:
    data = read_device_yaml(file, set(_YAML_SECTIONS) | set(_YAML_TOP))
    kwargs: dict = {"dummy_mass_kg": float(dummy_mass_kg)}
    for sec, names in _YAML_TOP.items():
        kwargs.update(section(file, data, sec, names))
    for sec, (attr, cls) in _YAML_SECTIONS.items():
        kwargs[attr] = section_dataclass(file, data, sec, cls)
    try:
        return LipeRigParams(**kwargs)
    except ValueError as err:
        raise ConfigError(f"{file}: invalid parameter values: {err}") from err


# --------------------------------------------------------------------------------------
# knee latch (pure Python, evaluated once per macro step)
# --------------------------------------------------------------------------------------
class KneeLatch:
    """State machine of the LIPE knee-ankle wire lock (rule in the module docstring)."""

    __slots__ = ("locked", "lock_angle_rad", "_armed", "_unloaded", "_p", "_k")

    def __init__(self, p: KneeParams):
        self._p = p
        self._k = p.locked_stiffness_Nm_per_rad
        self.locked = True
        self.lock_angle_rad = 0.0
        self._armed = False
        self._unloaded = False

    def update(self, knee_rad: float, dorsiflexion_rad: float, foot_fn_N: float) -> int:
        """Return +1 if the lock engaged, -1 if it released, 0 if unchanged."""
        p = self._p
        if self.locked:
            pawl_torque = self._k * (knee_rad - self.lock_angle_rad)
            if (
                dorsiflexion_rad > p.unlock_dorsiflexion_deg * DEG
                and pawl_torque < p.pawl_release_torque_Nm
            ):
                self.locked = False
                self._armed = False
                self._unloaded = False
                return -1
            return 0
        if knee_rad > p.arm_flexion_deg * DEG:
            self._armed = True
        if foot_fn_N < p.foot_unloaded_N:
            self._unloaded = True
        heel_strike = self._unloaded and foot_fn_N > p.foot_loaded_N
        if dorsiflexion_rad < (p.unlock_dorsiflexion_deg - p.relock_hysteresis_deg) * DEG and (
            (self._armed and knee_rad < p.relock_flexion_deg * DEG)
            or (heel_strike and knee_rad < p.heel_strike_relock_flexion_deg * DEG)
        ):
            self.locked = True
            self.lock_angle_rad = max(0.0, knee_rad)
            return 1
        return 0


# --------------------------------------------------------------------------------------
# the component
# --------------------------------------------------------------------------------------
_INPUTS = (Port("tau_hip", 2, "N*m"), Port("belt_speed", 1, "m/s"))
_OUTPUTS = (
    Port("q", 6, "rad"),
    Port("qd", 6, "rad/s"),
    Port("foot_fn", 2, "N"),
    Port("foot_ft", 2, "N"),
    Port("foot_cop_x", 2, "m"),
    Port("knee_locked", 2, "1"),
    Port("pelvis_y", 1, "m"),
    Port("fixture_force", 1, "N"),
    Port("e_mech_J", 1, "J"),
    Port("knee_locked_angle", 2, "rad"),
    Port("foot_slip", 2, "m"),
    Port("guide_margin", 1, "m"),
)
_E_MECH = 22  # index of e_mech_J in y
_FORCE = exu.OutputVariableType.Force


@dataclass
class _Leg:
    thigh: int = -1  # ODE2 index of the node's x coordinate
    shank: int = -1
    foot: int = -1
    knee: int = -1  # connector object numbers
    ankle: int = -1
    hip_load: int = -1
    contacts: list = field(default_factory=list)
    contact_local: list = field(default_factory=list)  # sphere centres in the foot frame
    latch: KneeLatch | None = None


@dataclass(frozen=True)
class _Const:
    """Constants used by the per-step output pass."""

    contact: tuple
    bodies: tuple
    k_lock: float
    k_free: float
    k_ankle: float
    knee_lo: float
    knee_hi: float
    k_knee_stop: float
    ankle_lo: float
    ankle_hi: float
    k_ankle_stop: float
    k_fix: float
    fix_lo: float
    fix_hi: float
    k_fix_stop: float
    foot_loaded: float


class LipeTreadmillRig:
    """Co-simulation component: the LIPE endurance rig on its treadmill (see module doc).

    Inputs ``tau_hip`` [left, right] (N m, flexion positive) and ``belt_speed`` (m/s,
    positive = walking forward).  Outputs (values at the current time): ``q``/``qd``
    [hip_l, hip_r, knee_l, knee_r, ankle_l, ankle_r] (rad, rad/s), ``foot_fn`` (N, >= 0:
    negative penalty forces during lift-off are reported as 0), ``foot_ft`` (N, belt force
    on the foot along +x), ``foot_cop_x`` (m, rig frame, relative to the hip; 0 unloaded),
    ``knee_locked`` (1/0), ``pelvis_y`` (hip height above the belt, m), ``fixture_force``
    (N, vertical force of the shelf on the pelvis, up positive), ``e_mech_J`` (J, see
    ``mechanical_energy``) and the walk metrics (docs/decisions.md, "What walks means"):
    ``knee_locked_angle`` (rad, knee flexion while the latch holds it, 0 while free: the
    stance knee's lock angle plus the lock spring's give), ``foot_slip`` (m, the distance
    the foot's loaded contact points slid over the belt in the current stance, weighted by
    their share of the foot's normal force; a stance is an interval with the foot loaded
    above ``knee.foot_loaded_N`` AND the knee locked -- the weight-bearing leg; the unlocked
    pre-swing and a swing foot brushing the belt are not stance; reset when a stance begins,
    kept until the next one) and
    ``guide_margin`` (m, distance of the pelvis guide to its nearer travel stop; < 0 on a
    stop).
    """

    input_ports = _INPUTS
    output_ports = _OUTPUTS

    def __init__(
        self,
        params: LipeRigParams,
        step_size_s: float = 1e-3,
        name: str = "mechanics",
        reflected_inertia_kgm2: float | None = None,
        start_legs_rad: tuple[float, float] = (0.0, 0.0),
    ):
        if not step_size_s > 0.0:
            raise ConfigError(f"{name}: step_size_s must be > 0, got {step_size_s}")
        self.start_legs_rad = start_legs_rad
        self.start_free_knees: tuple[bool, bool] = (False, False)
        if reflected_inertia_kgm2 is not None:
            params = replace(params, reflected_inertia_kgm2=float(reflected_inertia_kgm2))
        self.params = params
        self.name = name
        self.step_size_s = float(step_size_s)
        self.u = [0.0, 0.0, 0.0]
        self.y = [0.0] * sum(p.size for p in _OUTPUTS)
        self._wb = winter_body(params.dummy_mass_kg, height_for_leg_length(params.leg_length_m))
        self._tilt = math.radians(params.fixture.tilt_deg)
        self._SC = None
        self._mbs = None
        self._solver = None
        self.steps_taken = 0
        self._slip = [0.0, 0.0]  # foot_slip of the current stance, per leg [m]
        self._loaded = [False, False]

    @property
    def rotor_inertia_kgm2(self) -> tuple[float, float]:
        """The reflected rotor inertia each hip carries [kg m^2] (electrical/system.py takes
        its inertial torque before the mesh)."""
        return (self.params.reflected_inertia_kgm2,) * 2

    # ---- values the scenario feeds to the controller ------------------------------------
    @property
    def total_mass_kg(self) -> float:
        return self.params.total_mass_kg

    @property
    def hip_offset_rad(self) -> float:
        """Hip flexion of the standing posture: thigh vertical, pelvis tilted forward."""
        return self._tilt

    @property
    def leg_length_m(self) -> float:
        """Hip-to-ankle length (the stance sweep pivots about the ankle of a flat foot)."""
        return self._wb.leg_length_m

    @property
    def standing_belt_load_N(self) -> float:
        """Design belt load in standing: the weight not carried by the fixture spring."""
        return self.total_mass_kg * G_MPS2 * (1.0 - self.params.fixture.support_fraction)

    # ---- build ---------------------------------------------------------------------------
    def _segments(self):
        """Combined dummy + exoskeleton thigh, shank and foot (mass, inertia, COM;
        mechanics/segments.py); the thigh also carries the reflected rotor inertia."""
        p, wb, exo = self.params, self._wb, self.params.exo
        thigh = with_link(wb.thigh, exo.thigh_kg, exo.thigh_com_fraction)
        thigh = _Body(
            thigh.mass_kg, thigh.inertia_kgm2 + p.reflected_inertia_kgm2, thigh.com_from_joint_m
        )
        shank = with_link(wb.shank, exo.shank_kg, exo.shank_com_fraction)
        f = foot_with_plate(wb, exo.foot_kg)
        return thigh, shank, (f.mass_kg, f.inertia_kgm2, f.com_x_m, f.com_y_m)

    def _build(self) -> None:
        p, wb = self.params, self._wb
        fg = wb.foot_geometry
        kn, an, fx = p.knee, p.ankle, p.fixture
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        self._SC, self._mbs = SC, mbs

        m_tot = self.total_mass_kg
        y_ankle = -fg.sole_y_m
        self._y_hip0 = y_hip = y_ankle + wb.leg_length_m
        ground = mbs.AddNode(NodePointGround())
        m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))

        # pelvis: vertical translation only (the shelf fixes x and tilt)
        m_pel = wb.hat.mass_kg + p.exo.pelvis_kg + 2.0 * p.exo.hip_actuator_kg
        self._m_pelvis = m_pel
        hat_c = wb.hat.com_from_proximal_m * math.cos(self._tilt)
        self._pelvis_com_dy = (
            wb.hat.mass_kg * hat_c + p.exo.pelvis_kg * p.exo.pelvis_com_height_m
        ) / m_pel
        n_pel = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0]))
        rot_x_to_y = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
        o_pel = mbs.AddObject(
            ObjectMass1D(
                nodeNumber=n_pel,
                mass=m_pel,
                referencePosition=[0, y_hip, 0],
                referenceRotation=rot_x_to_y,
            )
        )
        m_hip = mbs.AddMarker(MarkerBodyPosition(bodyNumber=o_pel, localPosition=[0, 0, 0]))
        m_pel_y = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n_pel, coordinate=0))
        mbs.AddLoad(LoadCoordinate(markerNumber=m_pel_y, load=-m_pel * G_MPS2))
        self._fix_preload_N = fx.support_fraction * m_tot * G_MPS2
        self._fix_offset_m = self._fix_preload_N / fx.stiffness_N_per_m
        self._fixture = mbs.AddObject(
            ObjectConnectorCoordinateSpringDamperExt(
                markerNumbers=[m_ground, m_pel_y],
                nodeNumber=mbs.AddNode(
                    NodeGenericData(initialCoordinates=[0, 0, 0], numberOfDataCoordinates=3)
                ),
                stiffness=fx.stiffness_N_per_m,
                damping=fx.damping_Ns_per_m,
                offset=self._fix_offset_m,
                useLimitStops=True,
                limitStopsLower=-fx.travel_down_m,
                limitStopsUpper=fx.travel_up_m,
                limitStopsStiffness=fx.stop_stiffness_N_per_m,
                limitStopsDamping=fx.stop_damping_Ns_per_m,
            )
        )
        self._treadmill = Treadmill(mbs, p.contact, m_ground)

        thigh, shank, (mf, i_f, cfx, cfy) = self._segments()
        self._thigh, self._shank = thigh, shank
        self._foot_com = (mf, cfx, cfy)
        self._foot_mass, self._foot_inertia = mf, i_f
        lt, ls = wb.thigh.length_m, wb.shank.length_m

        def body(m, inertia, x, y):
            n = mbs.AddNode(
                NodeRigidBody2D(referenceCoordinates=[x, y, 0.0], initialCoordinates=[0, 0, 0])
            )
            o = mbs.AddObject(ObjectRigidBody2D(nodeNumber=n, mass=m, inertia=inertia))
            my = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=1))
            mbs.AddLoad(LoadCoordinate(markerNumber=my, load=-m * G_MPS2))
            mrot = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=2))
            return n, o, mrot

        def stops_node():
            return mbs.AddNode(
                NodeGenericData(initialCoordinates=[0, 0, 0], numberOfDataCoordinates=3)
            )

        self._legs: list[_Leg] = []
        nodes = []
        for _side in range(2):
            nt, ot, rt = body(
                thigh.mass_kg, thigh.inertia_kgm2, 0.0, y_hip - thigh.com_from_joint_m
            )
            y_knee = y_hip - lt
            ns, os_, rs = body(
                shank.mass_kg, shank.inertia_kgm2, 0.0, y_knee - shank.com_from_joint_m
            )
            nf, of, rf = body(mf, i_f, cfx, y_ankle + cfy)
            ct, cs = thigh.com_from_joint_m, shank.com_from_joint_m
            mt_h = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ot, localPosition=[0, ct, 0]))
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[m_hip, mt_h]))
            mt_k = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ot, localPosition=[0, ct - lt, 0]))
            ms_k = mbs.AddMarker(MarkerBodyPosition(bodyNumber=os_, localPosition=[0, cs, 0]))
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[mt_k, ms_k]))
            ms_a = mbs.AddMarker(MarkerBodyPosition(bodyNumber=os_, localPosition=[0, cs - ls, 0]))
            mf_a = mbs.AddMarker(MarkerBodyPosition(bodyNumber=of, localPosition=[-cfx, -cfy, 0]))
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[ms_a, mf_a]))
            # knee flexion = theta_thigh - theta_shank (marker0 shank, marker1 thigh)
            knee = mbs.AddObject(
                ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[rs, rt],
                    nodeNumber=stops_node(),
                    stiffness=kn.locked_stiffness_Nm_per_rad,
                    damping=kn.locked_damping_Nms_per_rad,
                    offset=0.0,
                    useLimitStops=True,
                    limitStopsLower=kn.min_deg * DEG,
                    limitStopsUpper=kn.max_deg * DEG,
                    limitStopsStiffness=kn.stop_stiffness_Nm_per_rad,
                    limitStopsDamping=kn.stop_damping_Nms_per_rad,
                )
            )
            # ankle dorsiflexion = theta_foot - theta_shank (marker0 shank, marker1 foot)
            ankle = mbs.AddObject(
                ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[rs, rf],
                    nodeNumber=stops_node(),
                    stiffness=an.stiffness_Nm_per_rad,
                    damping=an.damping_Nms_per_rad,
                    offset=0.0,
                    useLimitStops=True,
                    limitStopsLower=-an.plantar_deg * DEG,
                    limitStopsUpper=an.dorsal_deg * DEG,
                    limitStopsStiffness=an.stop_stiffness_Nm_per_rad,
                    limitStopsDamping=an.stop_damping_Nms_per_rad,
                )
            )
            hip_load = mbs.AddLoad(LoadCoordinate(markerNumber=rt, load=0.0))
            contacts = [
                self._treadmill.add_contact(of, x - cfx, fg.sole_y_m - cfy)
                for x in (fg.heel_x_m, fg.metatarsal_x_m)
            ]
            leg = _Leg(knee=knee, ankle=ankle, hip_load=hip_load, contacts=contacts)
            leg.contact_local = [(con.local_x_m, con.local_y_m) for con in contacts]
            leg.latch = KneeLatch(kn)
            self._legs.append(leg)
            nodes.append((nt, ns, nf))
        mbs.Assemble()
        self._o_pel = o_pel
        self._body_nodes = [n for leg_nodes in nodes for n in leg_nodes]  # thigh, shank, foot
        self._i_pel = mbs.GetNodeODE2Index(n_pel)
        for leg, (nt, ns, nf) in zip(self._legs, nodes, strict=True):
            leg.thigh = mbs.GetNodeODE2Index(nt)
            leg.shank = mbs.GetNodeODE2Index(ns)
            leg.foot = mbs.GetNodeODE2Index(nf)
        self._link_index = tuple(i for leg in self._legs for i in (leg.thigh, leg.shank, leg.foot))
        sd = mbs.systemData
        self._ref = [float(v) for v in sd.GetODE2Coordinates(exu.ConfigurationType.Reference)]
        self._set_knee = self._knee_setter()
        self._i_belt = mbs.GetNodeODE2Index(self._treadmill.node)
        ct = p.contact
        self._const = _Const(
            contact=(
                ct.stiffness_N_per_m,
                ct.damping_Ns_per_m,
                ct.friction_coefficient,
                ct.friction_zone_mps,
                ct.belt_radius_m,
                ct.sphere_radius_m,
            ),
            bodies=(
                (thigh.mass_kg, thigh.inertia_kgm2),
                (shank.mass_kg, shank.inertia_kgm2),
                (mf, i_f),
            ),
            k_lock=kn.locked_stiffness_Nm_per_rad,
            k_free=kn.free_stiffness_Nm_per_rad,
            k_ankle=an.stiffness_Nm_per_rad,
            knee_lo=kn.min_deg * DEG,
            knee_hi=kn.max_deg * DEG,
            k_knee_stop=kn.stop_stiffness_Nm_per_rad,
            ankle_lo=-an.plantar_deg * DEG,
            ankle_hi=an.dorsal_deg * DEG,
            k_ankle_stop=an.stop_stiffness_Nm_per_rad,
            k_fix=fx.stiffness_N_per_m,
            fix_lo=-fx.travel_down_m,
            fix_hi=fx.travel_up_m,
            k_fix_stop=fx.stop_stiffness_N_per_m,
            foot_loaded=kn.foot_loaded_N,
        )
        if any(self.start_legs_rad):  # the start in a step (gait.start: step)
            q0 = self._step_pose(self.start_legs_rad)
            sd.SetODE2Coordinates(q0, exu.ConfigurationType.Initial)

    def _step_pose(self, legs_rad: tuple[float, float]) -> list[float]:
        """Initial coordinates of the start in a step: each leg straight at its angle
        (left, right; from the vertical, flexion positive), knees locked straight; each foot
        flat where the ankle's range allows it, else tilted to the ankle's stop (a rear leg
        at -A would need A of dorsiflexion for a flat foot, more than the 15 deg stop: its
        foot stands on the ball); the pelvis as high as the higher of the two feet's lowest
        contact points asks (the other foot meets the belt in the settling time).
        Coordinates are displacements from the standing reference (angles world-fixed,
        counter-clockwise = flexion)."""
        for a in legs_rad:
            if not abs(a) < 0.7:
                raise ConfigError(f"{self.name}: a start leg angle of {a} rad is not a step")
        wb, c = self._wb, self._const
        lt, L = wb.thigh.length_m, wb.leg_length_m
        ct, cs = self._thigh.com_from_joint_m, self._shank.com_from_joint_m
        fg = wb.foot_geometry
        _, cfx, cfy = self._foot_com
        r_c = c.contact[5]
        # (leg angle, foot angle): ankle = foot - leg within [ankle_lo, ankle_hi]
        legs = [(a, min(max(0.0, a + c.ankle_lo), a + c.ankle_hi)) for a in legs_rad]

        def rise(phi: float, psi: float) -> float:
            # the lowest sole point's height change from standing, the hip fixed
            feet = (
                x * math.sin(psi) + (fg.sole_y_m + r_c) * (math.cos(psi) - 1.0)
                for x in (fg.heel_x_m, fg.metatarsal_x_m)
            )
            return L * (1.0 - math.cos(phi)) + min(feet)

        dy = -min(rise(phi, psi) for phi, psi in legs)  # no foot below the belt
        q = [0.0] * len(self._ref)
        q[self._i_pel] = dy
        for leg, (phi, psi) in zip(self._legs, legs, strict=True):
            sp, cp = math.sin(phi), math.cos(phi)
            q[leg.thigh : leg.thigh + 3] = [ct * sp, dy + ct * (1.0 - cp), phi]
            q[leg.shank : leg.shank + 3] = [(lt + cs) * sp, dy + (lt + cs) * (1.0 - cp), phi]
            ax, ay = L * sp, dy + L * (1.0 - cp)
            fx = ax + cfx * math.cos(psi) - cfy * math.sin(psi) - cfx
            fy = ay + cfx * math.sin(psi) + cfy * math.cos(psi) - cfy
            q[leg.foot : leg.foot + 3] = [fx, fy, psi]
        return q

    def _knee_setter(self):
        kn, mbs = self.params.knee, self._mbs

        def set_knee(leg: _Leg, locked: bool) -> None:
            if locked:
                mbs.SetObjectParameter(leg.knee, "stiffness", kn.locked_stiffness_Nm_per_rad)
                mbs.SetObjectParameter(leg.knee, "damping", kn.locked_damping_Nms_per_rad)
                mbs.SetObjectParameter(leg.knee, "offset", leg.latch.lock_angle_rad)
            else:
                mbs.SetObjectParameter(leg.knee, "stiffness", kn.free_stiffness_Nm_per_rad)
                mbs.SetObjectParameter(leg.knee, "damping", kn.free_damping_Nms_per_rad)
                mbs.SetObjectParameter(leg.knee, "offset", 0.0)

        return set_knee

    # ---- lifecycle -----------------------------------------------------------------------
    def initialize(self, t0: float) -> None:
        try:
            self._build()
            h = self.step_size_s
            self._solver = StepSolver(self._mbs, self.params.solver, h, self.name)
            self._solver.initialize()
            # settle standing (torques 0, belt 0), then restart from rest at that pose
            n_settle = int(round(self.params.solver.settle_time_s / h))
            for _ in range(n_settle):
                self._solver.solve_one()
            sd = self._mbs.systemData
            state = sd.GetSystemState(exu.ConfigurationType.Current)
            state[1] = [0.0] * len(state[1])  # velocities: at rest
            sd.SetSystemState(state, exu.ConfigurationType.Initial)
            for leg, free in zip(self._legs, self.start_free_knees, strict=True):
                if free:  # a leg the gait starts in its swing: its lock released
                    leg.latch.locked = False
                    self._set_knee(leg, False)
            self._solver.initialize()
        except StepError as err:
            raise InitError(f"{self.name}: settling the standing posture failed: {err}") from err
        except (RuntimeError, ValueError, TypeError) as err:
            raise InitError(f"{self.name}: building the Exudyn model failed: {err}") from err
        self._t0 = float(t0)
        self.steps_taken = 0
        self._tau = [0.0, 0.0]
        self._slip = [0.0, 0.0]
        self._loaded = [False, False]
        self._update_outputs()

    def step(self, t: float, h: float) -> None:
        if abs(h - self.step_size_s) > 1e-9 * self.step_size_s:
            raise StepError(
                f"{self.name}: step size {h} != configured {self.step_size_s}", t, self.name
            )
        if self._solver is None:
            raise StepError(f"{self.name}: step() before initialize()", t, self.name)
        u = self.u
        mbs = self._mbs
        # knee latches from the state at t (once per macro step)
        y = self.y
        for i, leg in enumerate(self._legs):
            change = leg.latch.update(y[2 + i], y[4 + i], y[12 + i])
            if change:
                self._set_knee(leg, change > 0)
                self._solver.force_jacobian[0] = True  # the knee stiffness switched
        tau = self._tau
        for i, leg in enumerate(self._legs):
            ti = u[i]
            if ti != tau[i]:
                if not math.isfinite(ti):
                    raise StepError(f"{self.name}: tau_hip[{i}] is {ti}", t, self.name)
                tau[i] = ti
                mbs.SetLoadParameter(leg.hip_load, "load", ti)
        vb = u[2]
        if not math.isfinite(vb):
            raise StepError(f"{self.name}: belt_speed is {vb}", t, self.name)
        self._treadmill.set_speed(vb)
        try:
            self._solver.solve_one()
        except StepError as err:
            err.t = t
            raise
        self.steps_taken += 1
        self._update_outputs()
        if not math.isfinite(self.y[_E_MECH]):
            raise StepError(f"{self.name}: state became NaN/inf", t, self.name)

    def terminate(self) -> None:
        if self._solver is not None:
            self._solver.release()
        self._solver = None
        self._mbs = None
        self._SC = None

    # ---- outputs -------------------------------------------------------------------------
    def _update_outputs(self) -> None:
        """Fill ``y`` from the current Exudyn state (one pass, plain floats).

        The belt forces are evaluated here with exactly the law of Exudyn's
        ``ObjectContactSphereSphere`` (impact model 0: normal force k * penetration - d *
        v_normal, friction mu * F_n * v_t / max(|v_t|, zone) against the slip velocity that
        includes both spheres' spin; CObjectContactSphereSphere.cpp) from the same state the
        solver converged to: about 4x cheaper than four ``GetObjectOutput`` calls.  The
        tests compare both on a walking run.
        """
        sd = self._mbs.systemData
        q = sd.GetODE2Coordinates().tolist()
        v = sd.GetODE2Coordinates_t().tolist()
        self._q, self._v = q, v
        ref = self._ref
        y = self.y
        tilt = self._tilt
        c = self._const
        k_c, d_c, mu, zone, r_b, r_c = c.contact
        r_sum = r_b + r_c
        w_belt = v[self._i_belt]
        g = G_MPS2
        ip = self._i_pel
        m_pel = self._m_pelvis
        qp = q[ip]
        e = 0.5 * m_pel * v[ip] ** 2 + m_pel * g * (self._y_hip0 + qp + self._pelvis_com_dy)
        pen_e = 0.0
        for i, leg in enumerate(self._legs):
            a, b, f = leg.thigh, leg.shank, leg.foot
            th_t, th_s, th_f = q[a + 2], q[b + 2], q[f + 2]
            w_t, w_s, w_f = v[a + 2], v[b + 2], v[f + 2]
            knee = th_t - th_s
            ankle = th_f - th_s
            y[i] = th_t + tilt
            y[2 + i] = knee
            y[4 + i] = ankle
            y[6 + i] = w_t
            y[8 + i] = w_t - w_s
            y[10 + i] = w_f - w_s
            # contacts: sphere centre position/velocity, Exudyn's sphere-sphere law
            xf, yf = ref[f] + q[f], ref[f + 1] + q[f + 1]
            vxf, vyf = v[f], v[f + 1]
            cs, sn = math.cos(th_f), math.sin(th_f)
            fn_sum = ft_sum = mom = slip_v = 0.0
            for lx, ly in leg.contact_local:
                rx = cs * lx - sn * ly
                ry = sn * lx + cs * ly
                px = xf + rx
                dy = yf + ry + r_b  # relative to the belt-sphere centre (0, -R)
                dist = math.sqrt(px * px + dy * dy)
                gap = dist - r_sum
                if gap >= 0.0:
                    continue
                n0x, n0y = px / dist, dy / dist
                vx = vxf - w_f * ry
                vy = vyf + w_f * rx
                sa = w_belt * (r_b + 0.5 * gap)  # belt surface: omega x (R + gap/2) n0
                sb = w_f * (-r_c - 0.5 * gap)  # foot sphere surface: omega x (-r - gap/2) n0
                dvx = vx - sb * n0y + sa * n0y
                dvy = vy + sb * n0x - sa * n0x
                vn = n0x * dvx + n0y * dvy
                fn = -k_c * gap - d_c * vn
                tx, ty = dvx - vn * n0x, dvy - vn * n0y
                rel = math.sqrt(tx * tx + ty * ty)
                fr = mu * fn / (zone if rel < zone else rel) if rel > 0.0 or zone > 0.0 else 0.0
                fx = fn * n0x - fr * tx
                fy = fn * n0y - fr * ty
                ft_sum += fx
                if fy > 0.0:
                    fn_sum += fy
                    mom += fy * px
                    slip_v += fy * rel
                pen_e += gap * gap
            y[12 + i] = fn_sum
            y[14 + i] = ft_sum
            y[16 + i] = mom / fn_sum if fn_sum > 0.0 else 0.0
            y[18 + i] = 1.0 if leg.latch.locked else 0.0
            y[23 + i] = knee if leg.latch.locked else 0.0
            # foot slip of this stance (loaded with the knee locked): the load-weighted slip
            # speed, integrated
            loaded = fn_sum > c.foot_loaded and leg.latch.locked
            if loaded:
                if not self._loaded[i]:
                    self._slip[i] = 0.0  # a new stance
                self._slip[i] += slip_v / fn_sum * self.step_size_s
            self._loaded[i] = loaded
            y[25 + i] = self._slip[i]
            # energy of this leg
            for (m, inertia), j in zip(c.bodies, (a, b, f), strict=True):
                e += 0.5 * (m * (v[j] ** 2 + v[j + 1] ** 2) + inertia * v[j + 2] ** 2)
                e += m * g * (ref[j + 1] + q[j + 1])
            if leg.latch.locked:
                e += 0.5 * c.k_lock * (knee - leg.latch.lock_angle_rad) ** 2
            else:
                e += 0.5 * c.k_free * knee * knee
            e += 0.5 * c.k_ankle * ankle * ankle
            e += _stop_energy(knee, c.knee_lo, c.knee_hi, c.k_knee_stop)
            e += _stop_energy(ankle, c.ankle_lo, c.ankle_hi, c.k_ankle_stop)
        y[20] = self._y_hip0 + qp
        y[21] = -float(self._mbs.GetObjectOutput(self._fixture, _FORCE))
        e += 0.5 * k_c * pen_e
        e += 0.5 * c.k_fix * (qp - self._fix_offset_m) ** 2
        e += _stop_energy(qp, c.fix_lo, c.fix_hi, c.k_fix_stop)
        y[22] = e
        y[27] = min(qp - c.fix_lo, c.fix_hi - qp)

    # ---- link frames for the 3D view (mechanics/links.py) ----------------------------------
    planar = True
    ground_level_m = 0.0  # the belt surface

    @property
    def links(self) -> tuple[Link, ...]:
        """The pelvis (frame at the hip, tilted with the shelf; the trunk drawn above it),
        then per leg (left, right) thigh, shank and foot (frames at their body nodes, the
        segment COMs)."""
        wb, exo = self._wb, self.params.exo
        fg = wb.foot_geometry
        lt, ls, hat = wb.thigh.length_m, wb.shank.length_m, wb.hat.length_m
        ct = with_link(wb.thigh, exo.thigh_kg, exo.thigh_com_fraction).com_from_joint_m
        cs = with_link(wb.shank, exo.shank_kg, exo.shank_com_fraction).com_from_joint_m
        f = foot_with_plate(wb, exo.foot_kg)
        foot_len = fg.toe_tip_x_m - fg.heel_x_m
        foot_c = (0.5 * (fg.toe_tip_x_m + fg.heel_x_m) - f.com_x_m, 0.5 * fg.sole_y_m - f.com_y_m)
        out = [Link("pelvis", (0.22, hat, 0.32), (0.0, 0.5 * hat, 0.0), BODY)]
        for side, lat in (("l", 0.1), ("r", -0.1)):
            out += [
                Link(f"thigh_{side}", (0.1, lt, 0.1), (0.0, ct - 0.5 * lt, 0.0), EXO, lat),
                Link(f"shank_{side}", (0.08, ls, 0.08), (0.0, cs - 0.5 * ls, 0.0), EXO, lat),
                Link(f"foot_{side}", (foot_len, -fg.sole_y_m, 0.1), (*foot_c, 0.0), EXO, lat),
            ]
        return tuple(out)

    def link_poses(self, out: list) -> None:
        """x, y, theta of every link of :attr:`links` at the current time into ``out`` (the
        coordinates of the last output pass: no Exudyn call)."""
        out[0] = 0.0  # the shelf holds the pelvis at x = 0 and at the tilt
        out[1] = self._y_hip0 + self._q[self._i_pel]
        out[2] = -self._tilt
        planar_poses(self._ref, self._q, self._link_index, out, 3)

    def link_poses_exudyn(self) -> list[tuple[float, float, float]]:
        """The poses of :meth:`link_poses` as Exudyn reports them (body and node outputs;
        for verification)."""
        mbs = self._mbs
        pos = exu.OutputVariableType.Position
        p = mbs.GetObjectOutputBody(self._o_pel, pos, localPosition=[0.0, 0.0, 0.0])
        return [(float(p[0]), float(p[1]), -self._tilt), *node_poses(mbs, self._body_nodes)]

    def foot_points(self) -> list[list[tuple[float, float, float]]]:
        """Per leg, per contact point (heel, ball): (x, y_lowest, v_x) [m, m, m/s].

        x and v_x of the contact sphere centre, y of the sphere's lowest point above the
        belt (negative = penetration).  Diagnostics for tests; not used by ``step``.
        """
        q, v, ref = self._q, self._v, self._ref
        rc = self.params.contact.sphere_radius_m
        out = []
        for leg in self._legs:
            i = leg.foot
            x, y, th = ref[i] + q[i], ref[i + 1] + q[i + 1], q[i + 2]
            cs, sn = math.cos(th), math.sin(th)
            pts = []
            for lx, ly in leg.contact_local:
                vx = v[i] - v[i + 2] * (sn * lx + cs * ly)
                pts.append((x + cs * lx - sn * ly, y + sn * lx + cs * ly - rc, vx))
            out.append(pts)
        return out

    def contact_forces_exudyn(self) -> list[list[tuple[float, float]]]:
        """Belt forces on each contact point as reported by Exudyn (for verification)."""
        return [[con.force() for con in leg.contacts] for leg in self._legs]

    def mechanical_energy(self) -> float:
        """Kinetic + gravitational potential + spring energy [J] at the current time.

        Included: translational and rotational kinetic energy of all bodies (the thigh's
        includes the reflected rotor inertia; the pelvis only translates), m g y_COM with
        y = 0 at the belt, the knee spring at its current (locked or free) setting, ankle
        springs, the fixture spring, joint and guide end stops and the contact penalty
        springs (k penetration^2 / 2).  Not included: the belt's own motion (an external
        energy source; it does work through friction), the spinning belt sphere, and the
        energy stored in the damped parts of the contact and stop laws.
        """
        return self.y[22]


def _stop_energy(x: float, lo: float, hi: float, k: float) -> float:
    if x < lo:
        return 0.5 * k * (x - lo) ** 2
    if x > hi:
        return 0.5 * k * (x - hi) ** 2
    return 0.0


__all__ = [
    "AnkleParams",
    "ExoMassParams",
    "FixtureParams",
    "KneeLatch",
    "KneeParams",
    "LipeRigParams",
    "LipeTreadmillRig",
    "SolverParams",
]
