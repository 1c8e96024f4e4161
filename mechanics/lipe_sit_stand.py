"""Exudyn model of LIPE worn by a Winter body for posture transfer (sit-to-stand and back).

Sagittal plane (x forward, y up, angles counter-clockwise), docs/reference.md LIPE and
docs/lipe_sit_stand.md for the decisions.  Bodies (``NodeRigidBody2D`` + ``ObjectRigidBody2D``,
revolute joints, as mechanics/cuhk_exo.py):

- trunk: the wearer's HAT (Winter, arms included: they hold the crutches) + the exoskeleton's
  pelvis part (frame, back plate, battery) + both hip actuators at the hip axis (lipe.yaml's
  masses: one exoskeleton, one parameter source);
- per leg: thigh and shank = Winter segments + the LIPE links (segments.with_link).  The feet
  stand still on the floor (sit-to-stand does not step): each ankle is a revolute joint to the
  ground, the foot a part of the ground.  Whether that holds is an output the scenario checks:
  the floor's force on the still foot (the pin's force plus the foot's own weight: Winter's
  foot and LIPE's footboard stand on the floor), normal (``foot_fn`` >= 0, no lift-off) and
  tangential (``foot_ft``, against the friction cone), and the centre of pressure of that
  force (``foot_cop_x``, from the ankle, within the sole from heel to toe tip: the foot's
  moment balance with the ankle torque, its weight and the tangential force at the sole);
  each foot reports half of both pins' force (the legs are parallel links between the same
  points: their split is indeterminate with both knees on their stops);
- each hip carries its actuator's reflected rotor + wave generator as a constant mass matrix on
  (omega_thigh - omega_trunk) (exact in 2D; mechanics/mhlrr_leg.py), from cosim/devices.py
  ``_reflected_rotors`` (the same electrical parts as the treadmill rig).

Joints: hips powered (input ``tau_hip``, flexion positive, on thigh and trunk), with ROM stops
(flexion 120 / extension 20 deg, REFERENCE).  Knees passive: the four-bar reduced to a revolute
joint with joint friction and end stops 0..120 deg, plus the gas spring (mechanics/gas_spring.py)
while the position limiter is closed (``limiter_closed``, the posture-transfer setting; open:
walking, the spring does not act).  The spring's torque is applied explicitly from the state at
the start of each step (its stiffness, < 50 N m/rad at the knee, is far below what an explicit
1 ms step tolerates).  Ankles passive: LIPE's spiral springs and stops (lipe.yaml).

Seat: a chair under the thighs, two contact points per thigh (at the hip and at half the thigh,
``seat_depth_m`` below the thigh axis: soft tissue and the exoskeleton's thigh cuff) on a flat
seat (``ObjectContactSphereSphere`` against a large ground sphere, as the treadmill belt;
mechanics/contact.py) whose height is where those points rest in the seated posture.

Crutches (a stated model of the wearer's upper limbs, docs/lipe_sit_stand.md): the wearer is a
paraplegic on two forearm crutches whose tips stand ``tip_ahead_m`` ahead of the ankles.  The
arms follow the same three-stage plan as the hips (the wearer's motor plan, started by the same
button -- the ``mode`` events -- as mechanics/patient_arms.py follows the gait clock).  Per
crutch, on the shoulders (``crutch_law``; applied explicitly from the state at the start of
each step, both crutches at the shoulder point of the symmetric model):

    F = share W / 2 e_y + k (p_plan - p) + c (v_plan - v),   F = 0 when F_y <= 0 (push only)

with p_plan the shoulder of the planned posture (``plan``: hip from the controller's reference,
knee and ankle waypoints below, forward kinematics from the ankle) raised by the push-up
(``PosturePlan.push_up``), ``share`` the planned share of the body weight on both crutches
(``PosturePlan.share``), and a pitch moment of the arms towards the planned trunk pitch while
they lean on the crutches.  Why each term (measured): near the straight leg a millimetre of
shoulder sag is degrees of knee flexion, so without the share and the push-up the knee stays
bent with the ankles on their stops; and the chain ankle - knee - (thigh + trunk) - shoulder
has a mirror solution (knee forward) that the plan meets late in the rise, which only the
trunk's pitch tells apart.  The crutch forces and moment are outputs (``crutch_fn``,
``crutch_ft``, ``crutch_moment``); the checks bound them (push only).  With the shoulders so
held and the hips servoed, the knees and ankles follow from the dynamics of the closed chain.

Plan (``PosturePlan``): stages of the controller's sequencer (controller/posture_reference.py,
passed in by the preset so that mechanics imports no controller); the knee and ankle move in
stage 2 only, along the same quintic smoothstep as the hip.

Outputs: see ``output_ports``; angles hip_l, hip_r, knee_l, knee_r, ankle_l, ankle_r (flexion /
dorsiflexion positive, 0 upright).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    LoadCoordinate,
    LoadForceVector,
    MarkerBodyPosition,
    MarkerBodyRigid,
    MarkerNodeCoordinate,
    NodeGenericData,
    NodePointGround,
    NodeRigidBody2D,
    ObjectConnectorCoordinateSpringDamperExt,
    ObjectContactSphereSphere,
    ObjectGenericODE2,
    ObjectGround,
    ObjectJointRevolute2D,
    ObjectRigidBody2D,
)

from exocore.component import Port
from exocore.errors import ConfigError, InitError, StepError
from exocore.units import DEG
from mechanics.device_yaml import read_device_yaml, section_dataclass
from mechanics.gas_spring import GasSpringParams, KneeGasSpring, KneeGeometry
from mechanics.links import BODY, EXO, Link, node_poses, planar_poses
from mechanics.segments import with_link
from mechanics.stepping import SolverParams, StepSolver
from mechanics.winter import winter_body

G_MPS2 = 9.81
DEFAULT_YAML = Path(__file__).with_name("devices") / "lipe_sit_stand.yaml"
_FORCE = exu.OutputVariableType.Force
TRANSFER_UP, TRANSFER_DOWN = 1, 2  # controller/posture_reference.py


@dataclass(frozen=True)
class ExoParams:
    pelvis_kg: float = 3.58
    hip_actuator_kg: float = 1.81
    thigh_kg: float = 1.2
    shank_kg: float = 1.1
    foot_kg: float = 0.6
    thigh_com_fraction: float = 0.40
    shank_com_fraction: float = 0.35
    pelvis_com_height_m: float = 0.15


@dataclass(frozen=True)
class GasSpringSection:
    """mechanics/gas_spring.py GasSpringParams + KneeGeometry + the limiter (1 closed)."""

    extended_length_m: float = 0.310
    nominal_force_N: float = 100.0
    stroke_m: float = 0.110
    k_factor: float = 1.3
    polytropic_n: float = 1.0
    friction_N: float = 20.0
    friction_speed_mps: float = 0.005
    start_play_m: float = 0.003
    cushion_m: float = 0.010
    cushion_stiffness_N_per_m2: float = 2.0e7
    end_damping_Ns_per_m: float = 300.0
    end_damping_zone_m: float = 0.010
    hinge_radius_m: float = 0.07
    engage_deg: float = 10.0
    guide_length_m: float = 0.105
    limiter_closed: float = 1.0

    def spring(self) -> GasSpringParams:
        names = {f.name for f in fields(GasSpringParams)}
        return GasSpringParams(**{k: getattr(self, k) for k in names})

    def geometry(self) -> KneeGeometry:
        return KneeGeometry(self.hinge_radius_m, self.engage_deg, self.guide_length_m)


@dataclass(frozen=True)
class JointParams:
    hip_min_deg: float = -20.0
    hip_max_deg: float = 120.0
    knee_min_deg: float = 0.0
    knee_max_deg: float = 120.0
    knee_damping_Nms_per_rad: float = 1.0
    ankle_min_deg: float = -30.0
    ankle_max_deg: float = 15.0
    ankle_stiffness_Nm_per_rad: float = 20.0
    ankle_damping_Nms_per_rad: float = 0.5
    stop_stiffness_Nm_per_rad: float = 1.0e4
    stop_damping_Nms_per_rad: float = 30.0


@dataclass(frozen=True)
class PostureParams:
    knee_sit_deg: float = 100.0
    ankle_sit_deg: float = 10.0
    ankle_stand_deg: float = 3.0


@dataclass(frozen=True)
class SeatParams:
    depth_m: float = 0.08
    stiffness_N_per_m: float = 5.0e4
    damping_Ns_per_m: float = 2.0e3
    friction_coefficient: float = 0.5
    friction_zone_mps: float = 0.02
    sphere_radius_m: float = 0.02
    surface_radius_m: float = 100.0


@dataclass(frozen=True)
class CrutchParams:
    tip_ahead_m: float = 0.35
    stiffness_N_per_m: float = 2.0e4
    damping_Ns_per_m: float = 1.5e3
    share_seated: float = 0.1
    share_transfer: float = 0.7
    share_standing: float = 0.3
    push_up_m: float = 0.015
    pitch_stiffness_Nm_per_rad: float = 600.0
    pitch_damping_Nms_per_rad: float = 60.0


@dataclass(frozen=True)
class LipeSitStandParams:
    wearer_mass_kg: float = 70.0
    wearer_height_m: float = 1.75
    exo: ExoParams = field(default_factory=ExoParams)
    gas_spring: GasSpringSection = field(default_factory=GasSpringSection)
    joints: JointParams = field(default_factory=JointParams)
    posture: PostureParams = field(default_factory=PostureParams)
    seat: SeatParams = field(default_factory=SeatParams)
    crutches: CrutchParams = field(default_factory=CrutchParams)
    solver: SolverParams = field(default_factory=lambda: SolverParams(settle_time_s=0.5))

    def __post_init__(self) -> None:
        problems = []
        if not 50.0 <= self.wearer_mass_kg <= 100.0:
            problems.append(
                f"wearer_mass_kg={self.wearer_mass_kg} outside 50-100 kg "
                "(REFERENCE LIPE: wearer 50-100 kg)"
            )
        if not 1.50 <= self.wearer_height_m <= 1.95:
            problems.append(f"wearer_height_m={self.wearer_height_m} outside 1.50-1.95 m")
        for sec in (self.exo, self.gas_spring, self.joints, self.posture, self.seat, self.crutches):
            for f in fields(sec):
                if not math.isfinite(getattr(sec, f.name)):
                    problems.append(f"{f.name} must be finite")
        if problems:
            raise ValueError("; ".join(problems))
        self.gas_spring.spring()  # its own checks

    @property
    def total_mass_kg(self) -> float:
        e = self.exo
        return (
            self.wearer_mass_kg
            + e.pelvis_kg
            + 2.0 * (e.hip_actuator_kg + e.thigh_kg + e.shank_kg + e.foot_kg)
        )

    @classmethod
    def from_yaml(
        cls,
        path: str | Path = DEFAULT_YAML,
        wearer_mass_kg: float = 70.0,
        wearer_height_m: float = 1.75,
    ) -> LipeSitStandParams:
        file = Path(path)
        secs = {
            "exoskeleton": ExoParams,
            "gas_spring": GasSpringSection,
            "joints": JointParams,
            "posture": PostureParams,
            "seat": SeatParams,
            "crutches": CrutchParams,
            "solver": SolverParams,
        }
        data = read_device_yaml(file, set(secs))
        try:
            v = {k: section_dataclass(file, data, k, c) for k, c in secs.items()}
            return cls(
                wearer_mass_kg=float(wearer_mass_kg),
                wearer_height_m=float(wearer_height_m),
                exo=v["exoskeleton"],
                gas_spring=v["gas_spring"],
                joints=v["joints"],
                posture=v["posture"],
                seat=v["seat"],
                crutches=v["crutches"],
                solver=v["solver"],
            )
        except ValueError as err:
            raise ConfigError(f"{file}: invalid parameter values: {err}") from err


def _quintic(x: float) -> float:
    x = 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


class PosturePlan:
    """The planned posture (hip, knee, ankle) [rad] over time: the controller's sequencer
    (``sequencer``: controller.posture_reference.PostureSequencer, duck-typed) fed with the
    run's ``mode`` requests ``events`` ((t, mode), sorted; the mode at 0 first), and the
    knee / ankle waypoints of ``posture`` moving in stage 2."""

    def __init__(self, sequencer, events, posture: PostureParams):
        self.seq = sequencer
        self.events = sorted(events)
        self.posture = posture
        self._mode = 0
        self._next = 0
        self._t = 0.0
        self.seq.reset()

    def share(self, crutches: CrutchParams) -> float:
        """The share of the body weight the arms plan to put on the crutches now (after
        ``at``): seated / standing values while holding, ramping to the transfer value in
        stage 1 (upper-limb support), held in stage 2, ramping to the end posture's in
        stage 3 (quintic)."""
        transfer, stage, x = self.seq.stage_time(self._t)
        if transfer == 0:
            return crutches.share_standing if self.seq.standing else crutches.share_seated
        start, end = (
            (crutches.share_seated, crutches.share_standing)
            if transfer == TRANSFER_UP
            else (crutches.share_standing, crutches.share_seated)
        )
        mid = crutches.share_transfer
        if stage == 1:
            return start + (mid - start) * _quintic(x)
        if stage == 2:
            return mid
        return mid + (end - mid) * _quintic(x)

    def push_up(self, crutches: CrutchParams) -> float:
        """How far above the planned posture the arms aim the shoulders now [m]: the push-up
        that keeps the knees straight (near straight a millimetre of sag is degrees of knee
        flexion, and the knee carries no load until it is on its stop; module docstring):
        ``push_up_m`` standing, rising over a sit-to-stand's stage 3 (straighten up: the knee
        plan is straight; earlier it would lift the feet off the floor, measured), released
        in a stand-to-sit's stage 1; 0 seated."""
        transfer, stage, x = self.seq.stage_time(self._t)
        d = crutches.push_up_m
        if transfer == 0:
            return d if self.seq.standing else 0.0
        if transfer == TRANSFER_UP:
            return d * _quintic(x) if stage == 3 else 0.0
        return d * (1.0 - _quintic(x)) if stage == 1 else 0.0

    def holding_standing(self) -> bool:
        """The plan holds the standing posture (no transfer running)."""
        return self.seq.transfer == 0 and self.seq.standing == 1

    def at(self, t: float) -> tuple[float, float, float]:
        self._t = t
        ev = self.events
        while self._next < len(ev) and ev[self._next][0] <= t + 1e-12:
            self._mode = int(ev[self._next][1])
            self.seq.update(ev[self._next][0], self._mode)  # a request starts at its time
            self._next += 1
        self.seq.update(t, self._mode)
        hip = self.seq.reference(t)[0]
        transfer, stage, x = self.seq.stage_time(t)
        po = self.posture
        sit = (po.knee_sit_deg * DEG, po.ankle_sit_deg * DEG)
        stand = (0.0, po.ankle_stand_deg * DEG)
        if transfer == 0:
            knee, ankle = stand if self.seq.standing else sit
            return hip, knee, ankle
        a, b = (sit, stand) if transfer == TRANSFER_UP else (stand, sit)
        u = 0.0 if stage == 1 else (_quintic(x) if stage == 2 else 1.0)
        return hip, a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u


_INPUTS = (Port("tau_hip", 2, "N*m"),)
_OUTPUTS = (
    Port("q", 6, "rad"),
    Port("qd", 6, "rad/s"),
    Port("foot_fn", 2, "N"),  # floor normal force under each sole (up +; foot weight in)
    Port("foot_ft", 2, "N"),  # floor tangential force per foot (forward +)
    Port("foot_cop_x", 2, "m"),  # its centre of pressure, from the ankle (fwd +)
    Port("seat_fn", 1, "N"),  # seat normal force, both thighs
    Port("crutch_fn", 2, "N"),  # vertical force of each crutch on the shoulders (up +)
    Port("crutch_ft", 2, "N"),  # horizontal force of each crutch on the shoulders (fwd +)
    Port("gas_force", 2, "N"),  # gas spring force on its mounts, per knee
    Port("gas_compression", 2, "m"),  # gas spring compression from its extended length
    Port("gas_torque", 2, "N*m"),  # the spring's knee torque, flexion + (extension < 0)
    Port("plan", 3, "rad"),  # planned hip, knee, ankle (the arms' set point)
    Port("cog_x", 1, "m"),
    Port("cog_y", 1, "m"),
    Port("e_mech_J", 1, "J"),
    Port("standing_knee", 2, "rad"),  # the knee while the plan holds the standing posture, else 0
    Port("crutch_moment", 1, "N*m"),  # the arms' pitch moment on the trunk, both crutches (CCW +)
    Port("foot_friction_use", 2, "1"),  # |foot_ft| / foot_fn: <= mu or the foot would slide
)


class LipeSitStand:
    """Co-simulation component (module docstring).  ``plan``: a :class:`PosturePlan`
    (None: hold the seated posture)."""

    input_ports = _INPUTS
    output_ports = _OUTPUTS
    planar = True
    ground_level_m = 0.0

    def __init__(
        self,
        params: LipeSitStandParams,
        step_size_s: float = 1e-3,
        name: str = "mechanics",
        plan: PosturePlan | None = None,
        reflected_inertia_kgm2: float = 0.0,
    ):
        if not step_size_s > 0.0:
            raise ConfigError(f"{name}: step_size_s must be > 0, got {step_size_s}")
        if not (math.isfinite(reflected_inertia_kgm2) and reflected_inertia_kgm2 >= 0.0):
            raise ConfigError(f"{name}: reflected_inertia_kgm2 must be >= 0")
        self.params = params
        self.name = name
        self.step_size_s = float(step_size_s)
        self.plan = plan
        self._rotor = float(reflected_inertia_kgm2)
        self._wb = winter_body(params.wearer_mass_kg, params.wearer_height_m)
        # the foot on the floor, per leg: the wearer's (Winter) + LIPE's footboard, whose COM
        # is taken at Winter's foot COM (estimate: the board spans the sole, heel -0.25 to
        # toe +0.75 foot lengths from the heel, so its middle is 0.25 foot lengths ahead of
        # the ankle: Winter's foot COM, half-way from the ankle to metatarsal head II)
        self._foot = (
            self._wb.foot.mass_kg + params.exo.foot_kg,
            self._wb.foot_geometry.com_x_m,
        )
        gs = params.gas_spring
        self.spring = KneeGasSpring(gs.spring(), gs.geometry())
        self.limiter_closed = gs.limiter_closed >= 0.5
        self.u = [0.0] * 2
        self.y = [0.0] * sum(p.size for p in _OUTPUTS)
        self._mbs = None
        self._solver = None
        self.steps_taken = 0
        po = params.posture
        self._plan_now = (0.0, po.knee_sit_deg * DEG, po.ankle_sit_deg * DEG)  # hip set later

    @property
    def total_mass_kg(self) -> float:
        return self.params.total_mass_kg

    @property
    def rotor_inertia_kgm2(self) -> tuple[float, float]:
        return (self._rotor, self._rotor)

    # ---- geometry ------------------------------------------------------------------------
    def _lengths(self):
        wb = self._wb
        return wb.shank.length_m, wb.thigh.length_m, wb.hat.length_m, -wb.foot_geometry.sole_y_m

    def forward(self, hip: float, knee: float, ankle: float):
        """Ankle, knee, hip, shoulder points (x, y) and the absolute CCW angles of shank,
        thigh, trunk for the joint angles (feet flat, ankle at x = 0)."""
        ls, lt, lh, ya = self._lengths()
        th_s = -ankle
        th_t = th_s + knee
        th_tr = th_t - hip
        pa = (0.0, ya)
        pk = (pa[0] - math.sin(th_s) * ls, pa[1] + math.cos(th_s) * ls)
        ph = (pk[0] - math.sin(th_t) * lt, pk[1] + math.cos(th_t) * lt)
        psh = (ph[0] - math.sin(th_tr) * lh, ph[1] + math.cos(th_tr) * lh)
        return pa, pk, ph, psh, (th_s, th_t, th_tr)

    def _seated_plan(self) -> tuple[float, float, float]:
        if self.plan is not None:
            return self.plan.at(0.0)
        po = self.params.posture
        return 100.0 * DEG, po.knee_sit_deg * DEG, po.ankle_sit_deg * DEG

    # ---- build ---------------------------------------------------------------------------
    def _build(self) -> None:
        p, wb = self.params, self._wb
        ex, jt, se, cr = p.exo, p.joints, p.seat, p.crutches
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        self._SC, self._mbs = SC, mbs
        ground = mbs.AddNode(NodePointGround())
        m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
        o_ground = mbs.AddObject(ObjectGround())
        ls, lt, lh, ya = self._lengths()
        hip0, knee0, ankle0 = self._seated_plan()
        _, pk, ph, psh, (ths, tht, thtr) = self.forward(hip0, knee0, ankle0)
        bodies = []

        def body(m, inertia, c_from_distal, length, th, distal):
            """Segment with its distal joint at ``distal`` (seated posture), COM
            ``c_from_distal`` along it; reference configuration upright (theta = 0) at the
            same distal joint, initial displacement to the seated pose."""
            x = distal[0] - math.sin(th) * c_from_distal
            y = distal[1] + math.cos(th) * c_from_distal
            n = mbs.AddNode(
                NodeRigidBody2D(referenceCoordinates=[x, y, 0.0], initialCoordinates=[0.0, 0.0, th])
            )
            o = mbs.AddObject(ObjectRigidBody2D(nodeNumber=n, mass=m, inertia=inertia))
            my = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=1))
            mbs.AddLoad(LoadCoordinate(markerNumber=my, load=-m * G_MPS2))
            rot = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=2))
            bodies.append((n, o, m, inertia))
            return o, rot, n

        def pin(o0, local0, o1, local1):
            m0 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=o0, localPosition=[*local0, 0]))
            m1 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=o1, localPosition=[*local1, 0]))
            return mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[m0, m1]))

        def rotational(m0, m1, lo_deg, hi_deg, k=0.0, d=0.0, offset=0.0):
            """Spring-damper on coordinate(m1) - coordinate(m0) (= the joint angle: every
            reference angle is 0) with end stops."""
            return mbs.AddObject(
                ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[m0, m1],
                    nodeNumber=mbs.AddNode(
                        NodeGenericData(initialCoordinates=[0, 0, 0], numberOfDataCoordinates=3)
                    ),
                    stiffness=k,
                    damping=d,
                    offset=offset,
                    useLimitStops=True,
                    limitStopsLower=lo_deg * DEG,
                    limitStopsUpper=hi_deg * DEG,
                    limitStopsStiffness=jt.stop_stiffness_Nm_per_rad,
                    limitStopsDamping=jt.stop_damping_Nms_per_rad,
                )
            )

        # trunk: HAT + exo pelvis part (COM pelvis_com_height_m above the hip) + 2 actuators
        # at the hip axis
        m_hat, c_hat = wb.hat.mass_kg, wb.hat.com_from_proximal_m
        m_act = 2.0 * ex.hip_actuator_kg
        m_tr = m_hat + ex.pelvis_kg + m_act
        c_tr = (m_hat * c_hat + ex.pelvis_kg * ex.pelvis_com_height_m) / m_tr
        i_tr = (
            wb.hat.inertia_kgm2
            + m_hat * (c_hat - c_tr) ** 2
            + ex.pelvis_kg * (0.3**2 / 12.0 + (ex.pelvis_com_height_m - c_tr) ** 2)
            + m_act * c_tr**2
        )
        o_tr, r_tr, n_tr = body(m_tr, i_tr, c_tr, lh, thtr, ph)
        self._c_tr = c_tr
        self._legs = []
        thigh = with_link(wb.thigh, ex.thigh_kg, ex.thigh_com_fraction)
        shank = with_link(wb.shank, ex.shank_kg, ex.shank_com_fraction)
        ct, cs = thigh.com_from_joint_m, shank.com_from_joint_m  # from the proximal joint
        self._seat_objs = []
        # the seat surface: where the contact points rest in the seated posture
        seat_pts = (0.0, 0.5 * lt)  # along the thigh from the hip
        pts_y = []
        for a in seat_pts:  # thigh frame: the hip at +ct... point a below the hip along -y
            lx, ly = -se.depth_m, -a  # the thigh's posterior side faces -x of its frame
            c, s = math.cos(tht), math.sin(tht)
            pts_y.append(ph[1] + s * lx + c * ly)
        y_seat = min(pts_y)
        self.seat_height_m = y_seat
        R = se.surface_radius_m
        o_seat = mbs.AddObject(ObjectGround(referencePosition=[0.0, y_seat - R, 0.0]))
        m_seat = mbs.AddMarker(MarkerBodyRigid(bodyNumber=o_seat, localPosition=[0, 0, 0]))
        for _side in range(2):
            o_s, r_s, n_s = body(shank.mass_kg, shank.inertia_kgm2, ls - cs, ls, ths, (0.0, ya))
            o_t, r_t, n_t = body(thigh.mass_kg, thigh.inertia_kgm2, lt - ct, lt, tht, pk)
            ankle = pin(o_ground, (0.0, ya), o_s, (0.0, -(ls - cs)))
            pin(o_s, (0.0, cs), o_t, (0.0, -(lt - ct)))  # knee
            pin(o_t, (0.0, ct), o_tr, (0.0, -c_tr))  # hip
            # joint angles as coordinate differences (every reference angle 0):
            # hip = th_t - th_tr, knee = th_t - th_s, ankle = -th_s
            rotational(r_tr, r_t, jt.hip_min_deg, jt.hip_max_deg)
            rotational(r_s, r_t, jt.knee_min_deg, jt.knee_max_deg, 0.0, jt.knee_damping_Nms_per_rad)
            rotational(
                r_s,
                m_ground,
                jt.ankle_min_deg,
                jt.ankle_max_deg,
                jt.ankle_stiffness_Nm_per_rad,
                jt.ankle_damping_Nms_per_rad,
            )
            loads = (
                mbs.AddLoad(LoadCoordinate(markerNumber=r_t, load=0.0)),  # hip: thigh
                mbs.AddLoad(LoadCoordinate(markerNumber=r_tr, load=0.0)),  # ... trunk
                mbs.AddLoad(LoadCoordinate(markerNumber=r_t, load=0.0)),  # knee: thigh
                mbs.AddLoad(LoadCoordinate(markerNumber=r_s, load=0.0)),
            )  # ... shank
            if self._rotor > 0.0:  # J N^2 (omega_thigh - omega_trunk)^2 / 2
                mm = np.zeros((6, 6))
                mm[2, 2] = mm[5, 5] = self._rotor
                mm[2, 5] = mm[5, 2] = -self._rotor
                mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n_t, n_tr], massMatrix=mm))
            contacts = []
            for a in seat_pts:
                rc = se.sphere_radius_m
                mk = mbs.AddMarker(
                    MarkerBodyRigid(bodyNumber=o_t, localPosition=[-se.depth_m + rc, ct - a, 0.0])
                )
                data = mbs.AddNode(
                    NodeGenericData(
                        initialCoordinates=[0.1, 0.0, 0.0, 0.0], numberOfDataCoordinates=4
                    )
                )
                contacts.append(
                    mbs.AddObject(
                        ObjectContactSphereSphere(
                            markerNumbers=[m_seat, mk],
                            nodeNumber=data,
                            spheresRadii=[R, rc],
                            dynamicFriction=se.friction_coefficient,
                            frictionProportionalZone=se.friction_zone_mps,
                            contactStiffness=se.stiffness_N_per_m,
                            contactDamping=se.damping_Ns_per_m,
                        )
                    )
                )
            self._legs.append(
                {"nodes": (n_s, n_t), "loads": loads, "ankle": ankle, "seat": contacts}
            )
        # crutches: tip on the floor ahead of the ankles -> shoulder, set point on the plan
        tip = (cr.tip_ahead_m, 0.0)
        self._tip = tip
        m_sh = mbs.AddMarker(
            MarkerBodyPosition(bodyNumber=o_tr, localPosition=[0.0, lh - c_tr, 0.0])
        )
        # both crutches act at the shoulders (the model is symmetric): one load, 2 x the law
        self._crutch_load = mbs.AddLoad(
            LoadForceVector(markerNumber=m_sh, loadVector=[0.0, 0.0, 0.0])
        )
        self._sh_set = (psh[0], psh[1], 0.0, 0.0)  # planned shoulder x, y and its velocity
        self._crutch_f = (0.0, 0.0)  # per crutch, on the shoulder (x forward, y up)
        # the arms' pitch moment on the trunk (both crutches), towards the planned trunk pitch
        self._pitch_load = mbs.AddLoad(LoadCoordinate(markerNumber=r_tr, load=0.0))
        self._pitch_set = (thtr, 0.0)
        self._pitch_m = 0.0
        self._n_tr = n_tr
        mbs.Assemble()
        self._bodies = [(mbs.GetNodeODE2Index(n), m, inertia) for n, _o, m, inertia in bodies]
        self._link_nodes = tuple(n for n, *_ in bodies)
        self._i_tr = mbs.GetNodeODE2Index(n_tr)
        self._i_legs = [tuple(mbs.GetNodeODE2Index(n) for n in leg["nodes"]) for leg in self._legs]
        sd = mbs.systemData
        self._ref = [float(v) for v in sd.GetODE2Coordinates(exu.ConfigurationType.Reference)]
        self._tau = [0.0] * 4  # hip l, hip r, knee l, knee r applied

    # ---- lifecycle -----------------------------------------------------------------------
    def initialize(self, t0: float) -> None:
        try:
            self._build()
            h = self.step_size_s
            self._solver = StepSolver(self._mbs, self.params.solver, h, self.name)
            self._solver.initialize()
            self._update_outputs()
            hip0 = self._seated_plan()[0]
            for _ in range(round(self.params.solver.settle_time_s / h)):
                y = self.y  # hold the hips at the seated plan (explicit PD, settling only)
                hold = [3000.0 * (hip0 - y[i]) - 150.0 * y[6 + i] for i in range(2)]
                self._apply_crutches()
                self._apply(hold)
                self._solver.solve_one()
                self._update_outputs()
            sd = self._mbs.systemData
            state = sd.GetSystemState(exu.ConfigurationType.Current)
            state[1] = [0.0] * len(state[1])
            sd.SetSystemState(state, exu.ConfigurationType.Initial)
            self._solver.initialize()
        except StepError as err:
            raise InitError(f"{self.name}: settling on the seat failed: {err}") from err
        except (RuntimeError, ValueError, TypeError) as err:
            raise InitError(f"{self.name}: building the Exudyn model failed: {err}") from err
        if self.plan is not None:
            self.plan.seq.reset()
            self.plan._next, self.plan._mode = 0, 0
        self.steps_taken = 0
        self._update_outputs()

    def _apply(self, tau_hip) -> None:
        """Hip torques (input) and the gas spring's knee torques (from the last outputs)."""
        mbs = self._mbs
        y = self.y
        tau = (tau_hip[0], tau_hip[1], y[27], y[28])
        for i in range(4):
            ti = tau[i]
            if ti != self._tau[i]:
                self._tau[i] = ti
                leg = self._legs[i % 2]
                a, b = (0, 1) if i < 2 else (2, 3)
                mbs.SetLoadParameter(leg["loads"][a], "load", ti)
                mbs.SetLoadParameter(leg["loads"][b], "load", -ti)

    def step(self, t: float, h: float) -> None:
        if abs(h - self.step_size_s) > 1e-9 * self.step_size_s:
            raise StepError(
                f"{self.name}: step size {h} != configured {self.step_size_s}", t, self.name
            )
        if self._solver is None:
            raise StepError(f"{self.name}: step() before initialize()", t, self.name)
        u = self.u
        if not (math.isfinite(u[0]) and math.isfinite(u[1])):
            raise StepError(f"{self.name}: input tau_hip is {u[:2]}", t, self.name)
        if self.plan is not None:
            hip, knee, ankle = self._plan_now = self.plan.at(t)
            sh = self.forward(hip, knee, ankle)[3]
            sh = (sh[0], sh[1] + self.plan.push_up(self.params.crutches))
            th = self.forward(hip, knee, ankle)[4][2]
            self._pitch_set = (th, (th - self._pitch_set[0]) / h)
            x0, y0 = self._sh_set[:2]
            self._sh_set = (sh[0], sh[1], (sh[0] - x0) / h, (sh[1] - y0) / h)
        self._apply_crutches()
        self._apply(u)
        try:
            self._solver.solve_one()
        except StepError as err:
            err.t = t
            raise
        self.steps_taken += 1
        self._update_outputs()
        if not math.isfinite(self.y[34]):
            raise StepError(f"{self.name}: state became NaN/inf", t, self.name)

    def terminate(self) -> None:
        if self._solver is not None:
            self._solver.release()
        self._solver = None
        self._mbs = None
        self._SC = None

    # ---- outputs -------------------------------------------------------------------------
    def _update_outputs(self) -> None:
        mbs = self._mbs
        sd = mbs.systemData
        q = sd.GetODE2Coordinates().tolist()
        v = sd.GetODE2Coordinates_t().tolist()
        self._q = q
        ref = self._ref
        y = self.y
        it = self._i_tr
        th_tr, w_tr = ref[it + 2] + q[it + 2], v[it + 2]
        seat = 0.0
        floor = [0.0, 0.0]  # both ankle pins: x, y
        ankle_tau = [0.0, 0.0]
        for side, (i_s, i_t) in enumerate(self._i_legs):
            th_s, th_t = ref[i_s + 2] + q[i_s + 2], ref[i_t + 2] + q[i_t + 2]
            w_s, w_t = v[i_s + 2], v[i_t + 2]
            knee, knee_d = th_t - th_s, w_t - w_s
            y[side] = th_t - th_tr
            y[2 + side] = knee
            y[4 + side] = -th_s
            y[6 + side] = w_t - w_tr
            y[8 + side] = knee_d
            y[10 + side] = -w_s
            leg = self._legs[side]
            # the floor's force on the leg: the ankle pin reports the force on the ground
            f = mbs.GetObjectOutput(leg["ankle"], _FORCE)
            floor[0] -= float(f[0])
            floor[1] -= float(f[1])
            ankle_tau[side] = self._ankle_torque(-th_s, -w_s)
            for c in leg["seat"]:
                seat += max(0.0, -float(mbs.GetObjectOutput(c, _FORCE)[1]))
            if self.limiter_closed:
                tq, fgas, s = self.spring.evaluate(knee, knee_d, True)
            else:
                tq = fgas = s = 0.0
            y[23 + side] = fgas
            y[25 + side] = s
            y[27 + side] = tq
        # The two legs are parallel links between the same two points (the sagittal model puts
        # both ankles and both hips at one point each): with both knees on their stops the
        # split of the pins' force between them is statically indeterminate (the solver's
        # multipliers may be +-MN while their sum is the weight), so each foot reports half
        # of the sum -- the model is symmetric.  What the sole feels is the floor's force on
        # the foot, which stands still: the pin's force plus the foot's own weight (wearer's
        # foot + LIPE's footboard, at Winter's foot COM: ``_foot``).  The COP from the foot's
        # moment balance about the ankle (h the ankle height, x_f its COM):
        # x_cop fn = tau_ankle + m_f g x_f - h ft, with tau_ankle the counter-clockwise
        # torque of the ankle spring / damper / stops on the shank (the foot receives -tau).
        m_f, x_f = self._foot
        h_a = self._lengths()[3]
        fx, fy = 0.5 * floor[0], 0.5 * floor[1] + m_f * G_MPS2
        for side in range(2):
            y[12 + side] = fy
            y[14 + side] = fx
            x_cop = (ankle_tau[side] + m_f * G_MPS2 * x_f - h_a * fx) / fy if fy > 1.0 else 0.0
            y[16 + side] = x_cop
        y[18] = seat
        # the shoulders (for the crutch law of the next step) and the crutch forces applied
        lh, c_tr = self._lengths()[2], self._c_tr
        xt, yt = ref[it] + q[it], ref[it + 1] + q[it + 1]
        self._pitch = (th_tr, w_tr)
        self._sh = (
            xt - math.sin(th_tr) * (lh - c_tr),
            yt + math.cos(th_tr) * (lh - c_tr),
            v[it] - math.cos(th_tr) * (lh - c_tr) * w_tr,
            v[it + 1] - math.sin(th_tr) * (lh - c_tr) * w_tr,
        )
        y[19] = y[20] = self._crutch_f[1]
        y[21] = y[22] = self._crutch_f[0]
        y[29], y[30], y[31] = self._plan_now
        e = m_tot = mx = my_ = 0.0
        for i, m, inertia in self._bodies:
            x, yy = ref[i] + q[i], ref[i + 1] + q[i + 1]
            mx += m * x
            my_ += m * yy
            m_tot += m
            e += 0.5 * (m * (v[i] ** 2 + v[i + 1] ** 2) + inertia * v[i + 2] ** 2) + m * G_MPS2 * yy
        for side in range(2):
            e += 0.5 * self._rotor * y[6 + side] ** 2
        y[32] = mx / m_tot
        y[33] = my_ / m_tot
        y[34] = e
        standing = self.plan is not None and self.plan.holding_standing()
        for side in range(2):
            y[35 + side] = y[2 + side] if standing else 0.0
        y[37] = self._pitch_m
        for side in range(2):  # below 20 N a foot is not counted (a lifted foot shows in foot_fn)
            y[38 + side] = abs(y[14 + side]) / y[12 + side] if y[12 + side] > 20.0 else 0.0

    def crutch_law(self, shoulder, planned, share: float) -> tuple[float, float]:
        """Force of one crutch on the shoulders (x forward, y up) [N]: the arms' planned
        push, ``share`` of the body weight on both crutches, plus the arm + crutch compliance
        towards the planned shoulder, F = share W / 2 e_y + k (p_plan - p) + c (v_plan - v);
        the tip can only push: F_y >= 0 (else F = 0: the crutch unloads)."""
        cr = self.params.crutches
        k, c = cr.stiffness_N_per_m, cr.damping_Ns_per_m
        fx = k * (planned[0] - shoulder[0]) + c * (planned[2] - shoulder[2])
        fy = (
            0.5 * share * self.params.total_mass_kg * G_MPS2
            + k * (planned[1] - shoulder[1])
            + c * (planned[3] - shoulder[3])
        )
        if fy <= 0.0:
            return 0.0, 0.0
        return fx, fy

    def _apply_crutches(self) -> None:
        cr = self.params.crutches
        share = cr.share_seated if self.plan is None else self.plan.share(cr)
        f = self._crutch_f = self.crutch_law(self._sh, self._sh_set, share)
        if f[1] > 0.0:  # the arms hold the trunk's pitch only while they lean on the crutches
            self._pitch_m = 2.0 * (
                cr.pitch_stiffness_Nm_per_rad * (self._pitch_set[0] - self._pitch[0])
                + cr.pitch_damping_Nms_per_rad * (self._pitch_set[1] - self._pitch[1])
            )
        else:
            self._pitch_m = 0.0
        self._mbs.SetLoadParameter(self._pitch_load, "load", self._pitch_m)
        self._mbs.SetLoadParameter(self._crutch_load, "loadVector", [2.0 * f[0], 2.0 * f[1], 0.0])

    def _ankle_torque(self, ankle: float, rate: float) -> float:
        """Counter-clockwise torque of the ankle spring, damper and stops on the shank [N m]
        at the dorsiflexion ``ankle`` and its rate (the spring acts on ankle = -theta_shank:
        k ankle + d rate, positive = tilting the shank back); the foot receives the
        opposite."""
        jt = self.params.joints
        t = jt.ankle_stiffness_Nm_per_rad * ankle + jt.ankle_damping_Nms_per_rad * rate
        lo, hi = jt.ankle_min_deg * DEG, jt.ankle_max_deg * DEG
        if ankle > hi:
            t += jt.stop_stiffness_Nm_per_rad * (ankle - hi) + jt.stop_damping_Nms_per_rad * rate
        elif ankle < lo:
            t += jt.stop_stiffness_Nm_per_rad * (ankle - lo) + jt.stop_damping_Nms_per_rad * rate
        return t

    # ---- link frames for the 3D view (mechanics/links.py) ---------------------------------
    @property
    def links(self) -> tuple[Link, ...]:
        """Trunk, then per leg (left, right) shank and thigh, frames at their COMs."""
        ls, lt, lh, _ = self._lengths()
        ex, wb = self.params.exo, self._wb
        ct = with_link(wb.thigh, ex.thigh_kg, ex.thigh_com_fraction).com_from_joint_m
        cs = with_link(wb.shank, ex.shank_kg, ex.shank_com_fraction).com_from_joint_m
        m_hat, c_hat = wb.hat.mass_kg, wb.hat.com_from_proximal_m
        m_tr = m_hat + ex.pelvis_kg + 2.0 * ex.hip_actuator_kg
        c_tr = (m_hat * c_hat + ex.pelvis_kg * ex.pelvis_com_height_m) / m_tr
        out = [Link("trunk", (0.22, lh, 0.32), (0.0, 0.5 * lh - c_tr, 0.0), BODY)]
        for side, lat in (("l", 0.1), ("r", -0.1)):
            out += [
                Link(f"shank_{side}", (0.08, ls, 0.08), (0.0, cs - 0.5 * ls, 0.0), EXO, lat),
                Link(f"thigh_{side}", (0.1, lt, 0.1), (0.0, ct - 0.5 * lt, 0.0), EXO, lat),
            ]
        return tuple(out)

    def link_poses(self, out: list) -> None:
        planar_poses(self._ref, self._q, (b[0] for b in self._bodies), out)

    def link_poses_exudyn(self) -> list[tuple[float, float, float]]:
        return node_poses(self._mbs, self._link_nodes)
