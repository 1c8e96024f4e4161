"""Device presets: what the master needs to know about each device it can simulate.

A preset names its part files (mechanics, electrical, CAN database), builds its mechanics
component, and says how that component is wired: the joint torque input port, the labels of
its joint-angle outputs (the powered joints come first, in contract order), the optional
controller inputs it can provide (controller/contract.py) and the ports recorded on the
device's contact / support topic.  The master (cosim/master.py) is the same for every device.

=========  ===================================================  =======  =================
device     mechanics                                            powered  controller inputs
=========  ===================================================  =======  =================
lipe       treadmill endurance rig, 70 kg dummy (lipe_rig.py)   2 hips   foot_force, mode
mhlrr      one-leg rehabilitation orthosis on its base          hip,     mode
           (mhlrr_leg.py), the wearer's leg attached            knee,
                                                                ankle
autolee2   3D self-balancing exoskeleton with its wearer on     12       foot_force,
           the ground (autolee2.py), standing in the            (6 per   foot_cop, zmp_x,
           controller's initial posture                         leg)     zmp_y, mode
cuhk_exo   sagittal exoskeleton + paraplegic wearer on two      hips,    foot_x, crutch_x,
           forearm crutches, overground (cuhk_exo.py), the      knees    cop_x, mode
           patient's arms in the model (patient_arms.py)
=========  ===================================================  =======  =================

``lipe_sit_stand``: LIPE worn by a Winter wearer on a chair with two crutches, sit-to-stand
and back (mechanics/lipe_sit_stand.py; the knee gas spring with its limiter closed), 2 hips
powered, controller input ``mode`` (the posture_transfer controller's requests).

Push events (scenario ``action: push``) need a mechanics ``push`` input: ``autolee2`` (3D, on
the waist COM) and ``cuhk_exo`` (sagittal, on the trunk COM: x and z only, a lateral y is a
ConfigError naming the event); lipe and mhlrr take none (an error naming the event).

CANopen (``can.profile: cia402``, canbus/cia402.py): every drive is a CiA 402 node read from
``eds_file``; ``canopen_od`` holds per-joint object values on top of it (what a DCF per drive
would hold; raw CANopen units, torques per mille of 6076h, positions in encoder increments).
The EDS was written for the LIPE hip drive (73.12 N*m rated, 160:1), so LIPE needs none.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Device:
    name: str
    mechanics_file: Path
    electrical_file: Path
    dbc_file: Path
    joints: tuple[str, ...]  # powered joints, contract order (labels of per-joint signals)
    angle_labels: tuple[str, ...]  # every element of the mechanics q / qd ports
    tau_port: str  # mechanics input port of the powered joints' torques
    inputs: tuple[str, ...]  # optional controller inputs the device provides
    contact_ports: tuple[tuple[str, tuple[str, ...] | None], ...]  # recorded as "contact"
    build: Callable  # (scenario, device, step_s) -> mechanics component
    # CiA 402 profile: the drives' EDS and per-joint object values ((index, sub) -> raw value;
    # empty: the EDS values for every joint)
    # controller input -> mechanics output of another name (default: the same name;
    # foot_force -> foot_fn, the load cells of the sagittal models)
    sensor_ports: Mapping[str, str] = field(
        default_factory=lambda: {"foot_force": "foot_fn"}, compare=False
    )
    # controller parameters the preset derives from the scenario (e.g. from the wearer),
    # for the ones the FMU declares; the scenario's controller.parameters override them
    controller_defaults: Callable | None = field(default=None, compare=False)
    eds_file: Path = PROJECT_ROOT / "canbus" / "eds" / "exo_drive.eds"
    canopen_od: tuple[Mapping[tuple[int, int], int | float], ...] = field(default=(), compare=False)

    @property
    def n_joints(self) -> int:
        return len(self.joints)


def _reflected_rotors(scenario, device: Device) -> tuple[float, ...]:
    """Each drive's motor rotor and wave generator reflected through its gear,
    (J_rotor + J_wg) N^2, from the electrical file (every device's rigid mechanics takes its
    rotors from here: one source); 0 with compliant gears, which carry rotor and wave
    generator themselves (electrical/gear_compliance.py)."""
    from electrical.system import ElectricalParams

    acts = ElectricalParams.from_yaml(device.electrical_file).actuators
    if scenario.electrical.gear_compliance:
        return (0.0,) * len(acts)
    return tuple(
        (a.motor.rotor_inertia_kg_m2 + a.harmonic_drive.wave_generator_inertia_kgm2)
        * a.harmonic_drive.ratio**2
        for a in acts
    )


def _lipe(scenario, device: Device, step_s: float):
    from mechanics.lipe_rig import LipeRigParams, LipeTreadmillRig

    mp = LipeRigParams.from_yaml(device.mechanics_file, dummy_mass_kg=scenario.body.mass_kg)
    rotor = _reflected_rotors(scenario, device)[0]  # one actuator for both hips
    rig = LipeTreadmillRig(mp, step_size_s=step_s, reflected_inertia_kgm2=rotor)
    if scenario.gait.start == "step":  # the legs where the controller's gait starts
        legs, free = _gait_start(scenario, rig.leg_length_m, rig.hip_offset_rad)
        rig.start_legs_rad, rig.start_free_knees = legs, free
    return rig


def _gait_start(
    scenario, leg_length_m: float, hip_offset_rad: float
) -> tuple[tuple[float, float], tuple[bool, bool]]:
    """Both legs' angles from the vertical [rad] at the start of the controller's gait
    (controller/gait_reference.py, start_step): the scenario's gait and the rig's geometry,
    overridden by controller.parameters as cosim/builder.py passes them; and which legs
    start in their swing with the knee's lock released (the right leg, at phase 0.5, when
    the stance is shorter than half the stride: it left the stance line (0.5 - beta) of a
    stride before the left heel strike the gait starts with, and its lock released in its
    terminal stance; docs/decisions.md, "The rig's gait")."""
    from controller.gait_reference import GaitParams, hip_reference

    g = scenario.gait
    values = {
        "speed_mps": g.speed_mps,
        "cadence_spm": g.cadence_spm,
        "stance_fraction": g.stance_fraction,
        "ramp_s": g.ramp_s,
        "leg_length_m": leg_length_m,
        "hip_offset_rad": hip_offset_rad,
    }
    names = {f.name for f in dataclasses.fields(GaitParams)} - {"start_step"}
    values |= {k: float(v) for k, v in scenario.controller.parameters.items() if k in names}
    gait = GaitParams(**values, start_step=1.0)
    ql, qr, _, _ = hip_reference(0.0, gait)
    legs = (ql - gait.hip_offset_rad, qr - gait.hip_offset_rad)
    return legs, (False, gait.stance_fraction < 0.5)


def _lipe_sit_stand(scenario, device: Device, step_s: float):
    """LIPE on a Winter wearer for posture transfer (mechanics/lipe_sit_stand.py).  The
    wearer's arms follow the same three-stage plan as the hips: the sequencer of the
    posture_transfer controller (controller/posture_reference.py) with the scenario's
    controller parameters (else the FMU's defaults), fed with the run's mode requests --
    ``controller.mode`` at 0 and every ``set_mode`` event (the crutch buttons).  The hip
    rotors from the electrical file, as the treadmill rig's (``_reflected_rotors``)."""
    from controller.posture_reference import PostureSequencer
    from controller.posture_transfer import PostureTransferParams
    from exocore.errors import ConfigError
    from mechanics.lipe_sit_stand import LipeSitStand, LipeSitStandParams, PosturePlan

    d = scenario.body
    mp = LipeSitStandParams.from_yaml(
        device.mechanics_file,
        wearer_mass_kg=d.mass_kg,
        wearer_height_m=d.height_m if d.height_m is not None else 1.75,
    )
    given = _numbers(scenario.controller.parameters, set(PostureTransferParams.names()))
    try:
        cp = PostureTransferParams(**given)
    except ValueError as err:  # out of the controller's ranges (its FMU declares the same)
        raise ConfigError(f"{scenario.source_path}: controller.parameters: {err}") from None
    events = [(0.0, scenario.controller.mode)]
    events += [(e.at_s, e.value) for e in scenario.events if e.action == "set_mode"]
    plan = PosturePlan(PostureSequencer(cp), events, mp.posture)
    rotor = _reflected_rotors(scenario, device)[0]  # the same actuator at both hips
    return LipeSitStand(mp, step_size_s=step_s, plan=plan, reflected_inertia_kgm2=rotor)


def _mhlrr(scenario, device: Device, step_s: float):
    from mechanics.mhlrr_leg import MhlrrLeg, MhlrrLegParams

    d = scenario.body
    mp = MhlrrLegParams.from_yaml(
        device.mechanics_file,
        wearer_mass_kg=d.mass_kg,
        wearer_height_m=d.height_m if d.height_m is not None else 1.65,
    )
    rotors = _reflected_rotors(scenario, device)  # hip, knee, ankle
    return MhlrrLeg(mp, step_size_s=step_s, reflected_inertia_kgm2=rotors)


def _numbers(parameters: Mapping, names) -> dict[str, float | int]:
    """The scenario's controller parameters among ``names`` that are numbers (or numeric
    text such as YAML 1.1's string 1e-3, as the contract check converts it for a Real): the
    models built here read them before the contract check, which then refuses a value of
    the wrong type (true / false, other text) naming the parameter."""
    from controller.contract import as_number

    out = {}
    for k, v in parameters.items():
        x = as_number(v)
        if k in names and isinstance(x, int | float) and not isinstance(x, bool):
            out[k] = x
    return out


def _autolee2(scenario, device: Device, step_s: float, **model_args):
    """The model starts in the posture the zmp_com controller holds at its first sample (its
    Python reference, controller/zmp_com.py, with the scenario's parameters): the wearer
    stands in it instead of falling into it from straight legs.  The drives' reflected motor
    rotors and wave generators come from the electrical file (``_reflected_rotors``:
    (J_rotor + J_wg) N^2, 0 with compliant gears, as the other devices).
    ``model_args`` go to the model (``device.build(..., exo_mass_scale=1.1)``:
    bench/autolee2_mass_study.py).  The hip centres sit at the controller's
    ``hip_half_width_m`` (the device's geometry and the gait plan agree)."""
    from controller.zmp_com import ZmpCom, ZmpComParams
    from exocore.errors import ConfigError
    from mechanics.autolee2 import AutoLee2

    d = scenario.body
    given = _numbers(scenario.controller.parameters, set(ZmpComParams.names()))
    try:
        first_params = ZmpComParams(**given)
    except ValueError as err:  # out of the controller's ranges (its FMU declares the same)
        raise ConfigError(f"{scenario.source_path}: controller.parameters: {err}") from None
    first = ZmpCom(first_params).step(0.0, [0.0] * 12, [0.0] * 12, mode=0)
    rotor = _reflected_rotors(scenario, device)
    return AutoLee2(
        hip_half_width_m=first_params.hip_half_width_m,  # the controller's step width
        rotor_inertia_kgm2=rotor,
        wearer_mass_kg=d.mass_kg,
        wearer_height_m=d.height_m if d.height_m is not None else 1.65,
        step_size_s=step_s,
        initial_q=first.q_ref,
        **model_args,
    )


def _cuhk_exo_odom_masses(scenario) -> dict[str, float]:
    """odom's eight-link mass parameters p, r, q for the scenario's wearer (Winter's tables,
    mechanics/cuhk_exo.py eight_link_mass_parameters; height 1.65 m when not given): another
    wearer needs no hand-set ODOM parameters."""
    from mechanics.cuhk_exo import eight_link_mass_parameters

    d = scenario.body
    height = d.height_m if d.height_m is not None else 1.65
    p, r, q = eight_link_mass_parameters(d.mass_kg, height)
    return {"p_kgm": p, "r_kgm": r, "q_kg": q}


def _cuhk_exo(scenario, device: Device, step_s: float):
    """CUHK-EXO with the patient's arms inside the mechanics (mechanics/patient_arms.py).
    The arms cannot read the controller: they follow the same metronome, a gait clock with
    the odom controller's timing parameters (``step_period_s``, ``swing_start``,
    ``swing_end``, ``first_swing``: the scenario's values, else odom's defaults) started when
    the controller's walk mode starts -- at 0 with ``controller.mode: 1``, else at the first
    ``set_mode`` event to 1 (None: the arms stand).  A later return to standing is not
    followed (the patient keeps the metronome; documented limitation).  Push events act on
    the trunk COM in the sagittal plane: a lateral (y) component is rejected here, before
    the run, naming the event."""
    from controller.odom import MODE_WALK, OdomParams
    from exocore.errors import ConfigError
    from mechanics.cuhk_exo import CuhkExo, CuhkExoParams
    from mechanics.patient_arms import GaitClock

    for i, e in enumerate(scenario.events):
        if e.action == "push" and e.force_N[1] != 0.0:
            raise ConfigError(
                f"{scenario.source_path}: events[{i}]: push force_N y = {e.force_N[1]} N: the "
                f"cuhk_exo model is sagittal (x forward, z up); give force_N: [x, 0, z]"
            )
    d = scenario.body
    params = CuhkExoParams.from_yaml(
        device.mechanics_file,
        wearer_mass_kg=d.mass_kg,
        wearer_height_m=d.height_m if d.height_m is not None else 1.70,
    )
    od = OdomParams()
    cp = _numbers(scenario.controller.parameters, ("step_period_s", "swing_start", "swing_end",
                                                   "first_swing"))  # fmt: skip
    walk_start = 0.0 if scenario.controller.mode == MODE_WALK else None
    if walk_start is None:
        starts = [
            e.at_s for e in scenario.events if e.action == "set_mode" and e.value == MODE_WALK
        ]
        walk_start = min(starts) if starts else None
    clock = GaitClock(
        step_period_s=float(cp.get("step_period_s", od.step_period_s)),
        swing_start=float(cp.get("swing_start", od.swing_start)),
        swing_end=float(cp.get("swing_end", od.swing_end)),
        first_swing=int(cp.get("first_swing", od.first_swing)),
        walk_start_s=walk_start,
    )
    return CuhkExo(params, step_size_s=step_s, patient_arms=clock)


def _cia402_joint_od(
    rated_torque_Nm: float, gear_ratio: int, reflected_inertia_kgm2: float
) -> dict[tuple[int, int], int | float]:
    """Object values of one CiA 402 joint drive on exo_drive.eds (encoder 16384 increments
    per motor revolution kept, an estimate as in the EDS):

    - 6076h rated torque = the reducer's rated output torque [mN*m]: torques travel in per
      mille of it (resolution rated / 1000);
    - 6072h max torque = 1000 per mille (the reducer rating, the controllers' tau_max);
    - 6091h gear ratio; 6065h following error window 0.05 rad in increments (as the EDS);
    - 2020h / 2021h CSP gains J omega_n^2 and 2 J omega_n on the reflected rotor inertia with
      omega_n = 2 pi 5 Hz (the EDS rule: LIPE's no-load bandwidth; estimates), 2022h quick
      stop damping = 2021h (as the EDS).
    """
    rad_per_inc = 2.0 * math.pi / (16384 * gear_ratio)
    w = 2.0 * math.pi * 5.0
    kd = round(2.0 * reflected_inertia_kgm2 * w, 1)
    return {
        (0x6076, 0): round(rated_torque_Nm * 1000),
        (0x6072, 0): 1000,
        (0x6091, 1): gear_ratio,
        (0x6091, 2): 1,
        (0x6065, 0): round(0.05 / rad_per_inc),
        (0x2020, 0): round(reflected_inertia_kgm2 * w * w, 1),
        (0x2021, 0): kd,
        (0x2022, 0): kd,
    }


# MHLRR (docs/reference.md, MHLRR): Copley drives on CANopen; rated torques of the HSG40 / HSG32 /
# HSG20 reducers 345 / 178 / 52 N*m, all 100:1; the CSP gains (2020h-2022h) on the reflected
# motor rotors alone, 100^2 x 1.562e-4 / 1.779e-4 / 1.409e-4 kg m^2 (electrical/parts/
# smp8024_24v.yaml, nbl9040_24v.yaml, ec60flat_24v.yaml; estimates), by the EDS's rule (LIPE's
# 2020h is designed on its rotor alone, 7.83 kg m^2) -- the mechanics carries rotor + wave
# generator (_reflected_rotors); the shipped MHLRR CANopen scenario runs CST, where only
# 2022h (quick stop) is read.  Torque resolution 0.345 / 0.178 / 0.052 N*m: against the
# mhlrr_ilc gains (kp 5000 / 2000 / 1000 N*m/rad) half a step is < 0.04 mrad of position
# error, far below the ~10 mrad tracking error (scenarios/mhlrr_ilc_canopen.yaml).
MHLRR_CANOPEN_OD = (
    _cia402_joint_od(345.0, 100, 1.562),
    _cia402_joint_od(178.0, 100, 1.779),
    _cia402_joint_od(52.0, 100, 1.409),
)

FEET = ("l", "r")
AUTOLEE2_JOINTS = tuple(
    f"{j}_{s}" for s in FEET for j in ("HAA", "HFE", "HEE", "KFE", "AIE", "ADP")
)
CUHK_JOINTS = ("hip_l", "hip_r", "knee_l", "knee_r")
DEVICES: dict[str, Device] = {
    "lipe": Device(
        name="lipe",
        mechanics_file=PROJECT_ROOT / "mechanics" / "devices" / "lipe.yaml",
        electrical_file=PROJECT_ROOT / "electrical" / "parts" / "lipe_electrical.yaml",
        dbc_file=PROJECT_ROOT / "canbus" / "dbc" / "lipe.dbc",
        joints=("hip_l", "hip_r"),  # LIPE: hips powered, knees and ankles passive
        angle_labels=("hip_l", "hip_r", "knee_l", "knee_r", "ankle_l", "ankle_r"),
        tau_port="tau_hip",
        inputs=("foot_force", "mode"),
        contact_ports=(
            ("foot_fn", FEET),
            ("foot_ft", FEET),
            ("foot_cop_x", FEET),
            ("knee_locked", FEET),
            ("pelvis_y", None),
            ("fixture_force", None),
            ("knee_locked_angle", FEET),
            ("foot_slip", FEET),
            ("guide_margin", None),
        ),
        build=_lipe,
    ),
    "lipe_sit_stand": Device(
        name="lipe_sit_stand",
        mechanics_file=PROJECT_ROOT / "mechanics" / "devices" / "lipe_sit_stand.yaml",
        electrical_file=PROJECT_ROOT / "electrical" / "parts" / "lipe_electrical.yaml",
        dbc_file=PROJECT_ROOT / "canbus" / "dbc" / "lipe.dbc",
        joints=("hip_l", "hip_r"),  # LIPE: hips powered, knees (gas spring) and ankles passive
        angle_labels=("hip_l", "hip_r", "knee_l", "knee_r", "ankle_l", "ankle_r"),
        tau_port="tau_hip",
        inputs=("mode",),
        contact_ports=(
            ("foot_fn", FEET),
            ("foot_ft", FEET),
            ("foot_cop_x", FEET),
            ("seat_fn", None),
            ("crutch_fn", FEET),
            ("crutch_ft", FEET),
            ("gas_force", FEET),
            ("gas_compression", FEET),
            ("gas_torque", FEET),
            ("plan", ("hip", "knee", "ankle")),
            ("cog_x", None),
            ("cog_y", None),
            ("standing_knee", FEET),
            ("crutch_moment", None),
            ("foot_friction_use", FEET),
        ),
        build=_lipe_sit_stand,
    ),
    "mhlrr": Device(
        name="mhlrr",
        mechanics_file=PROJECT_ROOT / "mechanics" / "devices" / "mhlrr.yaml",
        electrical_file=PROJECT_ROOT / "electrical" / "parts" / "mhlrr_electrical.yaml",
        dbc_file=PROJECT_ROOT / "canbus" / "dbc" / "mhlrr.dbc",
        joints=("hip", "knee", "ankle"),
        angle_labels=("hip", "knee", "ankle"),
        tau_port="tau",
        inputs=("mode",),
        contact_ports=(("base_force", ("x", "y")),),
        build=_mhlrr,
        canopen_od=MHLRR_CANOPEN_OD,
    ),
    "autolee2": Device(
        name="autolee2",
        mechanics_file=PROJECT_ROOT / "mechanics" / "autolee2.py",  # parameters in the module
        electrical_file=PROJECT_ROOT / "electrical" / "parts" / "autolee2_electrical.yaml",
        dbc_file=PROJECT_ROOT / "canbus" / "dbc" / "autolee2.dbc",
        joints=AUTOLEE2_JOINTS,
        angle_labels=AUTOLEE2_JOINTS,
        tau_port="tau",
        inputs=("foot_force", "foot_cop", "zmp_x", "zmp_y", "mode"),
        sensor_ports={"foot_force": "foot_fz"},  # the foot F/T sensors' normal force
        contact_ports=(
            ("foot_fz", FEET),
            ("foot_zmp", ("x_l", "y_l", "x_r", "y_r")),
            ("zmp_x", None),
            ("zmp_y", None),
            ("zmp_margin", None),
            ("support_fz", None),
            ("com", ("x", "y", "z")),
            ("sole_box", tuple(f"{a}_{s}" for s in FEET for a in ("xmin", "xmax", "ymin", "ymax"))),
            ("foot_contact", FEET),
            ("rom_margin", None),
        ),
        build=_autolee2,
    ),
    "cuhk_exo": Device(
        name="cuhk_exo",
        mechanics_file=PROJECT_ROOT / "mechanics" / "devices" / "cuhk_exo.yaml",
        electrical_file=PROJECT_ROOT / "electrical" / "parts" / "cuhk_exo_electrical.yaml",
        dbc_file=PROJECT_ROOT / "canbus" / "dbc" / "cuhk_exo.dbc",
        joints=CUHK_JOINTS,  # odom's contract order: L hip, R hip, L knee, R knee
        angle_labels=(*CUHK_JOINTS, "ankle_l", "ankle_r"),  # ankles passive
        tau_port="tau",
        inputs=("foot_x", "crutch_x", "cop_x", "mode"),  # the mechanics outputs of that name
        contact_ports=(
            ("foot_fn", FEET),
            ("sole_fn", ("heel_l", "ball_l", "heel_r", "ball_r")),
            ("crutch_fn", FEET),
            ("foot_x", FEET),
            ("front_foot_x", None),
            ("crutch_x", None),
            ("cop_x", None),
            ("cog_x", None),
            ("cog_y", None),
            ("support_fn", None),
            ("trunk_pitch", None),
            ("arm_push", FEET),
            ("crutch_swings", None),
        ),
        build=_cuhk_exo,
        controller_defaults=_cuhk_exo_odom_masses,
    ),
}
