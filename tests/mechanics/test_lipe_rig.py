"""LIPE treadmill rig: parameters, knee latch, standing balance, friction, walking."""

import math
from dataclasses import fields, replace

import numpy as np
import pytest
import yaml

from controller.gait_reference import GaitParams, hip_reference
from exocore.component import Component, flat_size, port_offsets
from exocore.errors import ConfigError, StepError
from mechanics.contact import BeltContactParams
from mechanics.lipe_rig import (
    DEFAULT_YAML,
    G_MPS2,
    AnkleParams,
    ExoMassParams,
    FixtureParams,
    KneeLatch,
    KneeParams,
    LipeRigParams,
    LipeTreadmillRig,
    SolverParams,
)

H = 1e-3
# PD gains that keep the hip torque demand within the harmonic drive's 120 N m repeated
# peak on this rig (the 7.83 kg m^2 reflected rotor inertia makes a tightly tracking PD
# need ~155 N m to follow the reference swing: J * max|q_ref''| = 7.9 * 19.1 rad/s^2).
KP, KD = 350.0, 50.0
OUT = port_offsets(LipeTreadmillRig.output_ports)
T_GAIT = 6.0  # gait checks start one stride after the 3 s ramps (start-up transient)


# ------------------------------------------------------------------------ parameters
def test_yaml_matches_code_defaults_and_cites_every_value():
    p = LipeRigParams.from_yaml()
    assert p == LipeRigParams()  # the device file and the dataclass defaults agree
    data = yaml.safe_load(DEFAULT_YAML.read_text())
    for name, section in data.items():
        for field_name, leaf in section.items():
            assert leaf["source"].strip(), f"{name}.{field_name} has no source"


def test_derived_quantities():
    rig = LipeTreadmillRig(LipeRigParams.from_yaml(dummy_mass_kg=70.0))
    assert rig.total_mass_kg == pytest.approx(83.0)  # 70 kg dummy + 13.0 kg LIPE
    assert rig.params.exo.total_kg == pytest.approx(13.0)
    assert rig.hip_offset_rad == pytest.approx(math.radians(12.0))
    assert rig.leg_length_m == pytest.approx(0.80)
    # rotor + wave generator: 8.33 kg m^2
    assert rig.params.reflected_inertia_kgm2 == pytest.approx((3060e-7 + 0.193e-4) * 160**2)
    assert rig.standing_belt_load_N == pytest.approx(0.25 * 83.0 * G_MPS2)
    assert flat_size(rig.input_ports) == 3 and flat_size(rig.output_ports) == 28
    assert isinstance(rig, Component)
    rig2 = LipeTreadmillRig(LipeRigParams(), reflected_inertia_kgm2=0.0)
    assert rig2.params.reflected_inertia_kgm2 == 0.0


def _write(tmp_path, data):
    f = tmp_path / "dev.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.mark.parametrize(
    "mutate, needle",
    [
        (lambda d: d["knee"].pop("free_stiffness_Nm_per_rad"), "knee.free_stiffness_Nm_per_rad"),
        (lambda d: d["ankle"].update(bogus={"value": 1, "source": "x"}), "bogus"),
        (lambda d: d["contact"]["stiffness_N_per_m"].update(value="stiff"), "contact.stiffness"),
        (lambda d: d["fixture"]["tilt_deg"].update(source=" "), "fixture.tilt_deg"),
        (lambda d: d.pop("solver"), "solver"),
        (lambda d: d["fixture"]["support_fraction"].update(value=1.5), "support_fraction"),
    ],
)
def test_bad_device_file_raises_config_error_naming_field(tmp_path, mutate, needle):
    data = yaml.safe_load(DEFAULT_YAML.read_text())
    mutate(data)
    f = _write(tmp_path, data)
    with pytest.raises(ConfigError) as err:
        LipeRigParams.from_yaml(f)
    assert str(f) in str(err.value) and needle in str(err.value)


def test_missing_file_and_bad_dummy_mass(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        LipeRigParams.from_yaml(tmp_path / "nope.yaml")
    with pytest.raises(ConfigError, match="dummy_mass_kg"):
        LipeRigParams.from_yaml(dummy_mass_kg=120.0)


def test_all_sections_have_yaml_fields():
    data = yaml.safe_load(DEFAULT_YAML.read_text())
    for sec, cls in [
        ("exoskeleton", ExoMassParams),
        ("fixture", FixtureParams),
        ("knee", KneeParams),
        ("ankle", AnkleParams),
        ("contact", BeltContactParams),
        ("solver", SolverParams),
    ]:
        assert set(data[sec]) == {f.name for f in fields(cls)}


# ------------------------------------------------------------------------ knee latch
def test_knee_latch_rules():
    d = math.radians
    lt = KneeLatch(KneeParams())
    assert lt.locked
    # dorsiflexion above 10 deg with the pawl loaded in flexion (knee pressed 1 mrad
    # beyond the lock angle -> 10 N m): stays locked
    assert lt.update(1e-3, d(12.0), 200.0) == 0 and lt.locked
    # pawl unloaded (hyperextension moment): releases
    assert lt.update(-1e-4, d(12.0), 200.0) == -1 and not lt.locked
    # pre-swing: knee still straight, foot loaded, not yet armed -> stays free
    assert lt.update(d(1.0), d(5.0), 100.0) == 0 and not lt.locked
    # swing: flexes past 10 deg (arms), extends again -> engages at full extension
    assert lt.update(d(40.0), d(0.0), 0.0) == 0
    assert lt.update(d(1.5), d(8.0), 0.0) == 0  # wire not slack yet (> 7 deg)
    assert lt.update(d(1.5), d(2.0), 0.0) == 1 and lt.locked
    assert lt.lock_angle_rad == pytest.approx(d(1.5))
    # heel-strike path: released, foot lifted and reloaded with the knee extended
    lt2 = KneeLatch(KneeParams())
    lt2.update(-1e-4, d(12.0), 100.0)
    assert lt2.update(d(5.0), d(3.0), 0.0) == 0  # in the air, not armed, 5 deg flexed
    assert lt2.update(d(9.0), d(3.0), 50.0) == 0  # lands outside the 8 deg catch window
    assert lt2.update(d(5.0), d(3.0), 50.0) == 1  # within it: engages at 5 deg
    assert lt2.lock_angle_rad == pytest.approx(d(5.0))


# ------------------------------------------------------------------------ helpers
def _pd(rig, t, gp, kp=KP, kd=KD):
    ql, qr, qdl, qdr = hip_reference(t, gp)
    y = rig.y
    rig.u[0] = kp * (ql - y[0]) + kd * (qdl - y[6])
    rig.u[1] = kp * (qr - y[1]) + kd * (qdr - y[7])


def _gait(rig, speed=0.6, ramp_s=3.0):
    return GaitParams(
        speed_mps=speed,
        cadence_spm=80.0,
        stance_fraction=0.6,
        leg_length_m=rig.leg_length_m,
        hip_offset_rad=rig.hip_offset_rad,
        ramp_s=ramp_s,
    )


@pytest.fixture(scope="module")
def standing():
    rig = LipeTreadmillRig(LipeRigParams.from_yaml())
    rig.initialize(0.0)
    y0 = list(rig.y)
    gp = _gait(rig, speed=0.0, ramp_s=1.0)  # amplitude 0: the PD holds the offset
    for k in range(1000):
        _pd(rig, k * H, gp)
        rig.step(k * H, H)
    return rig, y0


def test_standing_weight_balance(standing):
    rig, y0 = standing
    w = rig.total_mass_kg * G_MPS2
    for y in (y0, rig.y):
        fn = y[OUT["foot_fn"]]
        assert sum(fn) + y[OUT["fixture_force"].start] == pytest.approx(w, rel=5e-3)
        assert sum(fn) == pytest.approx(rig.standing_belt_load_N, rel=0.02)  # ~204 N
        assert fn[0] == pytest.approx(fn[1], rel=1e-6)
    q = rig.y[OUT["q"]]
    assert q[0] == pytest.approx(rig.hip_offset_rad, abs=1e-3)
    assert max(abs(a) for a in q[2:]) < math.radians(0.5)  # knees straight, feet flat
    assert rig.y[OUT["knee_locked"]] == [1.0, 1.0]
    cop = rig.y[OUT["foot_cop_x"]]
    fg = rig._wb.foot_geometry
    assert fg.heel_x_m < cop[0] < fg.metatarsal_x_m  # COP between heel and ball
    # settled: no motion, energy constant over the last second
    assert max(abs(v) for v in rig.y[OUT["qd"]]) < 1e-3
    assert rig.y[OUT["e_mech_J"].start] == pytest.approx(y0[22], abs=0.05)


def test_start_in_a_step():
    """gait.start: step -- the rig settles in the step the controller's gait starts with:
    the legs near +-A, both feet on the belt (friction holds the step: tan A < mu), the rear
    foot on its ball with the ankle past the 10 deg that releases its knee, the pelvis off
    its guide's stops."""
    amp = GaitParams(cadence_spm=61.0, stance_fraction=0.5).amplitude_rad  # 21.5 deg
    assert math.tan(amp) < LipeRigParams().contact.friction_coefficient
    rig = LipeTreadmillRig(LipeRigParams.from_yaml(), start_legs_rad=(amp, -amp))
    rig.initialize(0.0)
    q = rig.y[OUT["q"]]
    off = rig.hip_offset_rad
    assert q[0] - off == pytest.approx(amp, abs=math.radians(1.5))
    assert q[1] - off == pytest.approx(-amp, abs=math.radians(1.5))
    assert max(abs(k) for k in q[2:4]) < math.radians(1.0)  # knees locked straight
    assert q[5] > math.radians(10.0)  # rear ankle dorsiflexed: its knee may release
    assert q[4] < 0.0  # front foot flat: ankle plantar flexed
    fn = rig.y[OUT["foot_fn"]]
    assert min(fn) > 20.0  # both feet loaded
    assert sum(fn) + rig.y[OUT["fixture_force"].start] == pytest.approx(
        rig.total_mass_kg * G_MPS2, rel=0.02
    )
    assert rig.y[OUT["guide_margin"].start] > 0.0
    # two straight legs at +-A put the hip L (1 - cos A) below standing, less the rear
    # foot's rise on its ball
    drop = rig.leg_length_m * (1.0 - math.cos(amp))
    standing = LipeTreadmillRig(LipeRigParams.from_yaml())
    standing.initialize(0.0)
    lower = standing.y[OUT["pelvis_y"].start] - rig.y[OUT["pelvis_y"].start]
    assert 0.5 * drop < lower < drop  # measured 47 mm of 56
    with pytest.raises(ConfigError, match="not a step"):
        LipeTreadmillRig(LipeRigParams(), start_legs_rad=(0.8, -0.8)).initialize(0.0)


def test_start_in_a_step_with_the_rear_leg_in_its_swing():
    """A stance shorter than half the stride starts the right leg (phase 0.5) in its swing:
    the rig releases its knee's lock after the settling (cosim/devices.py _gait_start), the
    front knee stays locked, and the latch relocks the free knee by its own rule."""
    amp = GaitParams(cadence_spm=59.1, stance_fraction=0.384).amplitude_rad  # 17 deg
    rig = LipeTreadmillRig(LipeRigParams.from_yaml(), start_legs_rad=(amp, -0.5 * amp))
    rig.start_free_knees = (False, True)
    rig.initialize(0.0)
    assert rig.y[OUT["knee_locked"]] == [1.0, 0.0]
    assert rig.y[OUT["knee_locked_angle"].start + 1] == 0.0  # free: no locked angle
    assert rig.y[OUT["guide_margin"].start] > 0.0


def test_belt_friction_law_when_sliding():
    """Hips held stiffly, belt running: the feet slide and F_t = -mu F_n (Coulomb)."""
    rig = LipeTreadmillRig(LipeRigParams.from_yaml())
    rig.initialize(0.0)
    gp = _gait(rig, speed=0.0, ramp_s=1.0)
    for k in range(600):
        _pd(rig, k * H, gp, kp=4000.0, kd=400.0)
        rig.u[2] = min(0.3, k * H)
        rig.step(k * H, H)
    fn, ft = rig.y[OUT["foot_fn"]], rig.y[OUT["foot_ft"]]
    mu = rig.params.contact.friction_coefficient
    for i in range(2):
        assert fn[i] > 50.0
        assert ft[i] == pytest.approx(-mu * fn[i], rel=0.02)  # belt drags the feet back


def test_passive_rig_does_not_gain_energy():
    """No torque, no belt: after a kick the mechanical energy can only decrease."""
    rig = LipeTreadmillRig(LipeRigParams.from_yaml())
    rig.initialize(0.0)
    e = []
    for k in range(700):
        rig.u[0] = 30.0 if k < 100 else 0.0  # left hip flexion kick, then passive
        rig.step(k * H, H)
        if k >= 100:
            e.append(rig.y[OUT["e_mech_J"].start])
    e = np.array(e)
    assert np.all(np.diff(e) < 0.02)  # numerical jitter << 1 J
    assert e[-1] < e[0]


def test_step_errors():
    rig = LipeTreadmillRig(LipeRigParams.from_yaml())
    with pytest.raises(StepError):
        rig.step(0.0, H)  # before initialize
    rig.initialize(0.0)
    with pytest.raises(StepError):
        rig.step(0.0, 2 * H)
    rig.u[0] = float("nan")
    with pytest.raises(StepError) as err:
        rig.step(0.0, H)
    assert err.value.t == 0.0 and err.value.component == "mechanics"
    rig.terminate()
    rig.terminate()


# ------------------------------------------------------------------------ walking
def _stances(fn, load=50.0, gap=50, min_len=200):
    """Loaded intervals (samples) of one foot: F_n > load, gaps < 50 ms merged, >= 0.2 s."""
    m = np.concatenate([[0], (fn > load).astype(int), [0]])
    d = np.diff(m)
    out = []
    for s, e in zip(np.where(d == 1)[0], np.where(d == -1)[0], strict=True):
        if out and s - out[-1][1] <= gap:
            out[-1] = (out[-1][0], e)
        else:
            out.append((s, e))
    return [(s, e) for s, e in out if e - s >= min_len and e < len(fn)]  # complete ones


@pytest.fixture(scope="module")
def walk():
    # the rotor alone (7.83 kg m^2): the test's PD gait below was designed with it
    rig = LipeTreadmillRig(LipeRigParams.from_yaml(), reflected_inertia_kgm2=3060e-7 * 160**2)
    rig.initialize(0.0)
    gp = _gait(rig)
    n = 15000
    t = np.arange(1, n + 1) * H
    y = np.zeros((n, len(rig.y)))
    tau = np.zeros((n, 2))
    vx = np.zeros((n, 2))
    hmin = np.zeros((n, 2))
    f_exu = []
    for k in range(n):
        _pd(rig, k * H, gp)
        rig.u[2] = 0.6 * min(1.0, k * H / 3.0)
        tau[k] = rig.u[:2]
        rig.step(k * H, H)
        y[k] = rig.y
        for i, pts in enumerate(rig.foot_points()):
            vx[k, i] = 0.5 * (pts[0][2] + pts[1][2])
            hmin[k, i] = min(pts[0][1], pts[1][1])
        if k % 11 == 0:
            f_exu.append((list(rig.y[12:16]), rig.contact_forces_exudyn()))
    return dict(t=t, y=y, tau=tau, vx=vx, hmin=hmin, f_exu=f_exu, rig=rig)


def test_walk_no_nan_no_fall_torque_within_drive_peak(walk):
    y, t, tau = walk["y"], walk["t"], walk["tau"]
    assert np.all(np.isfinite(y))
    after = t > 4.0  # belt and amplitude ramps end at 3 s
    p = walk["rig"].params.fixture
    y0 = walk["rig"]._y_hip0
    pel = y[after, OUT["pelvis_y"].start]
    assert pel.min() > y0 - 0.8 * p.travel_down_m  # never sits on the guide stop
    assert np.abs(tau[after]).max() < 120.0  # harmonic drive repeated peak (REFERENCE)
    assert np.all(y[:, OUT["foot_fn"]] >= 0.0)


def test_walk_feet_alternate_with_stance_and_swing_every_stride(walk):
    y, t, vx = walk["y"], walk["t"], walk["vx"]
    fn = y[:, OUT["foot_fn"]]
    period = 1.5  # 80 steps/min
    starts = {}
    for leg in range(2):
        # the first stride after the ramps (ending at 3 s) is a transient
        st = [(s, e) for s, e in _stances(fn[:, leg]) if t[s] > T_GAIT]
        # one stance per stride, 0.5-0.75 s long (reference stance 0.6 * 1.5 s = 0.9 s
        # including the light pre-swing contact, which is not counted as loaded)
        assert len(st) == pytest.approx((t[-1] - T_GAIT) / period, abs=1.0)
        durs = np.array([(e - s) * H for s, e in st])
        assert np.all((durs > 0.5) & (durs < 0.75))
        gaps = np.diff([t[s] for s, _ in st])
        assert np.allclose(gaps, period, atol=0.02)  # periodic, locked to the stride
        # stance foot moves backwards at the belt speed (force-weighted mean velocity)
        for s, e in st:
            w = fn[s:e, leg]
            v_mean = np.sum(w * vx[s:e, leg]) / np.sum(w)
            assert v_mean == pytest.approx(-0.6, abs=0.03)
        # swing: from the first unloaded sample after a stance to the next stance
        for (_, e0), (s1, _) in zip(st[:-1], st[1:], strict=True):
            z = np.where(fn[e0:s1, leg] <= 0.0)[0]
            assert len(z) > 0  # the foot does leave the belt
            a = e0 + z[0]
            assert (s1 - a) * H > 0.4
            clear = np.mean(fn[a:s1, leg] <= 0.0)
            assert clear > 0.6  # clears the belt for most of the swing
            assert walk["hmin"][a:s1, leg].max() > 0.02  # lifted by > 2 cm
        starts[leg] = np.array([t[s] for s, _ in st])
    # legs alternate: right stance starts half a stride after the left one
    n = min(len(starts[0]), len(starts[1]))
    lag = (starts[1][:n] - starts[0][:n]) % period
    assert np.allclose(lag, 0.5 * period, atol=0.05)


def test_walk_knees_lock_in_stance_and_flex_in_swing(walk):
    y, t = walk["y"], walk["t"]
    after = t > T_GAIT
    fn = y[:, OUT["foot_fn"]]
    for leg in range(2):
        locked = y[after, OUT["knee_locked"].start + leg]
        knee = y[after, OUT["q"].start + 2 + leg]
        assert 0.3 < locked.mean() < 0.7
        assert np.degrees(knee.max()) > 30.0  # swing flexion
        assert np.degrees(knee.min()) > -1.0  # end stop at full extension
        # heavily loaded stance (> 150 N) happens with the knee locked
        heavy = fn[after, leg] > 150.0
        assert locked[heavy].mean() > 0.95


def test_walk_metric_outputs(walk):
    """knee_locked_angle, foot_slip and guide_margin against the other outputs and the
    contact points' own velocities (docs/decisions.md, "What walks means")."""
    y, t, vx = walk["y"], walk["t"], walk["vx"]
    p = walk["rig"].params
    fn = y[:, OUT["foot_fn"]]
    for leg in range(2):
        locked = y[:, OUT["knee_locked"].start + leg] > 0.5
        knee = y[:, OUT["q"].start + 2 + leg]
        ang = y[:, OUT["knee_locked_angle"].start + leg]
        assert np.array_equal(ang, np.where(locked, knee, 0.0))
        slip = y[:, OUT["foot_slip"].start + leg]
        assert np.all(slip >= 0.0) and np.all(np.isfinite(slip))
        stance = (fn[:, leg] > p.knee.foot_loaded_N) & locked
        # the slip grows only in stance and restarts at each stance
        grows = np.diff(slip) > 0.0
        assert not np.any(grows & ~stance[1:])
        starts = np.nonzero(stance[1:] & ~stance[:-1])[0] + 1
        assert np.all(slip[starts] <= slip[starts - 1] + 1e-12) or len(starts) == 0
        # after the ramps: a flat stance foot rides the belt (slip of a few mm per stance,
        # bounded by the mean |v_foot - v_belt| of the contact points' velocities)
        after = t > T_GAIT
        ends = [e for e in np.nonzero(stance[:-1] & ~stance[1:])[0] if after[e]]
        assert ends
        assert slip[ends].max() < 0.05
        v_rel = np.abs(vx[:, leg] + 0.6)
        for e in ends:
            s0 = starts[starts <= e].max()
            assert slip[e] <= 1.5 * v_rel[s0 : e + 1].sum() * H + 0.005
    fx = p.fixture
    q_pel = y[:, OUT["pelvis_y"].start] - walk["rig"]._y_hip0
    margin = np.minimum(q_pel + fx.travel_down_m, fx.travel_up_m - q_pel)
    assert np.allclose(y[:, OUT["guide_margin"].start], margin, atol=1e-12)


def test_walk_contact_forces_equal_exudyn_output(walk):
    for y, forces in walk["f_exu"]:
        for i in range(2):
            fn = sum(max(0.0, f[1]) for f in forces[i])
            ft = sum(f[0] for f in forces[i])
            assert y[i] == pytest.approx(fn, abs=1e-6)
            assert y[2 + i] == pytest.approx(ft, abs=1e-6)


def test_other_dummy_mass_builds():
    rig = LipeTreadmillRig(replace(LipeRigParams(), dummy_mass_kg=90.0))
    rig.initialize(0.0)
    w = rig.total_mass_kg * G_MPS2
    assert sum(rig.y[12:14]) + rig.y[21] == pytest.approx(w, rel=5e-3)
