"""ElectricalSystem.step's inlined hot path against the method-based composition.

``step`` writes the parts' relations out (electrical/system.py, _hot_path_setup) for speed.
``MethodComposed`` below is the step as it was written before that (calling the motor,
drive, gear, thermal and battery methods); every output, state and event must stay bit for
bit identical over runs that visit every branch: current and voltage limits, overspeed,
the i^2 t fold-back, regeneration and the brake chopper, backdriving, undervoltage cut-out
and recovery, battery cutoff and brown-out, compliant gears, three different actuators,
and a change of the step length (the cached ZOH factors).  Every test runs three times:
with the C twins of the joint loops (cosim/native/joints.c, rigid gears) and of the step
(cosim/native/electrical_step.c), with the C joint loops and the Python step, and all in
Python.
"""

import dataclasses
import math
import random
import struct
from typing import ClassVar

import pytest

import electrical.system as system_module
from cosim.errors import StepError
from cosim.native import joints as native_joints
from electrical.battery import Battery
from electrical.system import (
    LIPE_ELECTRICAL_YAML,
    PARTS_DIR,
    SINKS,
    ElectricalParams,
    ElectricalSystem,
)

LIPE = ElectricalParams.from_yaml(LIPE_ELECTRICAL_YAML)
MHLRR = ElectricalParams.from_yaml(PARTS_DIR / "mhlrr_electrical.yaml")


@pytest.fixture(autouse=True, params=["native", "native_joints", "python"])
def joint_loops(request, monkeypatch):
    if request.param != "python" and native_joints() is None:
        pytest.skip("the C helper cannot be built here")
    if request.param == "native" and system_module._c_step is None:
        pytest.skip("the C helper cannot be built here")
    if request.param == "python":
        monkeypatch.setattr(system_module, "native_joints", lambda: None)
    if request.param != "native":
        monkeypatch.setattr(system_module, "_c_step", None)
    return "python" if request.param == "python" else "native"


class MethodComposed(ElectricalSystem):
    """The reference: the component step composed from the part methods."""

    def step(self, t: float, h: float) -> None:
        bat = self.battery
        enabled = not bat.cutoff
        p_bus = self._ref_actuators(enabled, t)
        p_chop = self._chopper(p_bus)
        i_b, sat = bat.bus_current(p_bus + p_chop)
        if sat and enabled:  # brown-out: latch the cutoff, drives off, recompute the step
            bat.trip()
            p_bus = self._ref_actuators(False, t)
            p_chop = self._chopper(p_bus)
            i_b, sat = bat.bus_current(p_bus + p_chop)
        if sat:
            raise StepError(
                f"battery cannot supply the standby load ({p_bus:.1f} W > "
                f"{bat.max_power_W():.1f} W max)",
                t,
                self.name,
            )
        if p_chop > 0.0 and not self._chopping:
            self.events.append((t, "brake_chopper_on", {"p_chopper_W": p_chop, "soc": bat.soc}))
        self._chopping = p_chop > 0.0
        v_bus = bat.terminal_voltage(i_b)
        p_chem = bat.chemical_power_W(i_b)
        ps = self._p
        ps["loss_chopper"] = p_chop
        ps["loss_batt"] = p_chem - v_bus * i_b
        es = self._e
        for k in SINKS:
            es[k] += ps[k] * h
        de = p_chem * h - self._e_c  # Kahan-compensated sum (long runs)
        e = self._e_batt + de
        self._e_c = (e - self._e_batt) - de
        self._e_batt = e
        t_amb = self.params.ambient_degC
        bat.step(i_b, h, t_amb)
        pcu, pfr, cur, tau = self._pcu, self._pfr, self._i, self._tau
        for j, (m, d, g) in enumerate(zip(self.motors, self.drives, self.gear_avg, strict=True)):
            c = self.compliance[j]
            if c is not None:  # semi-implicit Euler: speed first, then angle
                c.omega += h * (self._t_gear[j] - tau[j]) / c.j
                c.theta += h * c.omega
                c.z = self._z_new[j]
            m.step_thermal(pcu[j], pfr[j], t_amb, h)
            d.step(cur[j], h)
            g.add(tau[j], abs(self._wm[j]), h)
            was = d.enabled
            d.update_undervoltage(v_bus)
            if d.enabled != was:
                kind = "drive_enabled" if d.enabled else "drive_undervoltage"
                self.events.append((t + h, kind, {"joint": j, "v_bus": v_bus}))
        self._v_bus = v_bus
        self._i_b = i_b
        self._ref_write(i_b, v_bus)
        if self._win is not None:
            self._win.add(self, i_b, h)

    def _ref_actuators(self, enabled: bool, t: float) -> float:
        """Per-joint currents, torques and powers for the step; returns the bus power."""
        u, n = self.u, self.n
        v_bus = self._v_bus
        p_base = self.params.baseline_power_W
        p_bus = p_base
        p_drive = p_gear = p_cu_sum = p_fr_sum = p_mech_sum = p_comp = 0.0
        cur, tau, wm, pm, pmech = self._i, self._tau, self._wm, self._pm, self._pmech
        pcu, pfr, lim = self._pcu, self._pfr, self._lim
        for j in range(n):
            tau_cmd = u[j]
            qd = u[n + j]
            if not (-1e12 < tau_cmd < 1e12 and -1e12 < qd < 1e12 and -1e12 < u[2 * n + j] < 1e12):
                raise StepError(
                    f"non-finite input at joint {j}: tau_cmd = {tau_cmd!r}, qd = {qd!r}, "
                    f"q = {u[2 * n + j]!r}",
                    t,
                    self.name,
                )
            motor = self.motors[j]
            drive = self.drives[j]
            gear = self.gears[j]
            comp = self.compliance[j]
            if comp is not None:
                q = u[2 * n + j]
                if not comp.started:  # unloaded flexspline, rotor moving with the joint
                    comp.theta, comp.omega, comp.z, comp.started = q, qd, 0.0, True
                w_gear = comp.omega  # the gear turns with the rotor, not with the joint
            else:
                w_gear = qd
            w = gear.ratio * w_gear
            r = motor.resistance_ohm()
            if enabled and drive.enabled:
                i = drive.current(tau_cmd, v_bus, w, r)
                lim[j] = 1.0 if drive.limited else 0.0
            else:
                i = 0.0
                lim[j] = 1.0 if tau_cmd != 0.0 else 0.0
            t_loss = motor.loss_torque(w)
            tau_in = motor.k * i - t_loss
            tau_out = gear.output_torque(tau_in, w_gear)
            p_gear += (gear.ratio * tau_in - tau_out) * w_gear
            if comp is not None:
                dd = w_gear - qd
                d = comp.theta - q
                t_h, self._z_new[j] = comp.hysteresis_torque(d)
                self._t_gear[j] = tau_out
                t_s = comp.elastic_torque(d) + comp.c * dd + t_h
                p_gear += comp.c * dd * dd  # flexspline structural damping
                # rotor kinetic + flexspline energy change and hysteresis loss
                p_comp += tau_out * w_gear - t_s * qd - comp.c * dd * dd
                tau_out = t_s
            p_cu = r * i * i
            p_m = p_cu + motor.k * w * i
            p_in = drive.input_power(p_m, i, v_bus)
            cur[j] = i
            tau[j] = tau_out
            wm[j] = w
            pm[j] = p_m
            pmech[j] = tau_out * qd
            pcu[j] = p_cu
            pfr[j] = t_loss * w
            p_drive += p_in - p_m
            p_cu_sum += p_cu
            p_fr_sum += pfr[j]
            p_mech_sum += pmech[j]
            p_bus += p_in
        ps = self._p
        ps["baseline"] = p_base
        ps["loss_drive"] = p_drive
        ps["loss_gear"] = p_gear
        ps["compliance"] = p_comp
        ps["loss_copper"] = p_cu_sum
        ps["loss_motor_friction"] = p_fr_sum
        ps["mech_joint"] = p_mech_sum
        return p_bus

    def _ref_write(self, i_b: float, v_bus: float) -> None:
        y, o, n, bat = self.y, self._off, self.n, self.battery
        for name, src in (
            ("tau_joint", self._tau),
            ("i_motor", self._i),
            ("omega_motor", self._wm),
            ("p_elec_motor", self._pm),
            ("p_mech_joint", self._pmech),
            ("current_limited", self._lim),
        ):
            k = o[name]
            y[k : k + n] = src
        t_amb = self.params.ambient_degC
        f_skin = self.params.skin_temperature_fraction
        kw, kh, ks = o["t_winding_degC"], o["t_housing_degC"], o["t_skin_degC"]
        ke, kz, ka = o["drive_enabled"], o["gear_torque_zone"], o["tau_gear_avg_Nm"]
        for j, m in enumerate(self.motors):
            th = m.thermal.t2_degC
            y[kw + j] = m.thermal.t1_degC
            y[kh + j] = th
            y[ks + j] = t_amb + f_skin * (th - t_amb)
            y[ke + j] = 1.0 if self.drives[j].enabled else 0.0
            y[kz + j] = float(self.gears[j].torque_zone(abs(self._tau[j])))
            y[ka + j] = self.gear_avg[j].value_Nm
        y[o["v_bus"]] = v_bus
        y[o["v_cell"]] = v_bus / bat.p.cells_in_series
        y[o["i_batt"]] = i_b
        y[o["soc"]] = bat.soc
        y[o["soe"]] = bat.soe
        y[o["v_ocv"]] = bat.ocv
        y[o["p_batt"]] = v_bus * i_b
        y[o["e_batt_J"]] = self._e_batt
        y[o["cutoff"]] = 1.0 if bat.cutoff else 0.0
        y[o["t_batt_degC"]] = bat.t_degC
        ps, es = self._p, self._e
        for k, name in self._p_out:  # p_mech_joint is per joint (written above)
            y[k] = ps[name]
        for k, name in self._e_out:
            y[k] = es[name]
        y[o["e_rc_stored_J"]] = bat.stored_rc_energy_J()


def bits(values) -> bytes:
    return struct.pack(f"<{len(values)}d", *values)


def state(s: ElectricalSystem) -> tuple:
    b = s.battery
    parts = [
        (m.thermal.t1_degC, m.thermal.t2_degC, d.i2t_A2, d.enabled, d.limited, a.sums)
        for m, d, a in zip(s.motors, s.drives, s.gear_avg, strict=True)
    ]
    comp = [None if c is None else (c.theta, c.omega, c.z) for c in s.compliance]
    return (b.slow_state(), b.cutoff, b.heat_W, dict(s._e), s._e_batt, parts, comp)


def run_pair(params, n, inputs, compliance=False, h_of=lambda k: 0.001):
    """Step both with the same inputs; compare outputs, states and events every step."""
    fast = ElectricalSystem(params, n, gear_compliance=compliance)
    ref = MethodComposed(params, n, gear_compliance=compliance)
    assert bits(fast.y) == bits(ref.y)
    t = 0.0
    fast._set_zoh(h_of(0))
    expect_c = system_module.native_joints() is not None and not compliance
    assert (fast._native is not None) == expect_c
    for k, row in enumerate(inputs):
        h = h_of(k)
        fast.u[:] = row
        ref.u[:] = row
        fast.step(t, h)
        ref.step(t, h)
        assert bits(fast.y) == bits(ref.y), f"step {k}"
        assert state(fast) == state(ref), f"step {k}"
        assert fast.events == ref.events, f"step {k}"
        t += h
    return fast


def gait(n_steps, n, amp_tau, amp_qd, seed, bias=0.0):
    rng = random.Random(seed)
    rows = []
    for k in range(n_steps):
        ph = [2.0 * math.pi * 0.9 * k * 1e-3 + 2.0 * math.pi * j / n for j in range(n)]
        tau = [amp_tau * math.sin(p) + bias + rng.gauss(0.0, 5.0) for p in ph]
        qd = [amp_qd * math.cos(p + 0.7) + rng.gauss(0.0, 0.05) for p in ph]
        q = [0.4 * math.sin(p) for p in ph]
        rows.append(tau + qd + q)
    return rows


def test_gait_with_limits_overspeed_and_regeneration():
    # up to 150 N*m (above the 15 A peak) and 3.5 rad/s joint speed (beyond the voltage
    # limit: overspeed branch), torque against motion (regeneration into a full pack ->
    # brake chopper, backdriven gear)
    s = run_pair(LIPE, 2, gait(3000, 2, 150.0, 3.5, seed=1))
    kinds = {e[1] for e in s.events}
    assert "brake_chopper_on" in kinds
    k = s._off["current_limited"]
    assert any(s.y[k : k + 2])


def test_i2t_fold_back_and_step_length_change():
    rows = [[120.0, -90.0, 0.2, -0.1, 0.0, 0.0]] * 400
    s = run_pair(LIPE, 2, rows, h_of=lambda k: 0.1 if k < 300 else 0.0005)
    assert s.drives[0].i2t_A2 > s.drives[0]._i_cont2  # folded back to the continuous current


def test_undervoltage_cutoff_and_brown_out():
    weak = dataclasses.replace(LIPE.battery, r0_ohm=0.35, cutoff_cell_V=2.0)
    s = run_pair(
        dataclasses.replace(LIPE, battery=weak, initial_soc=0.05),
        2,
        gait(600, 2, 60.0, 0.3, seed=2, bias=200.0),
    )
    assert {"drive_undervoltage", "drive_enabled"} <= {e[1] for e in s.events}
    s = run_pair(LIPE.with_conditions(initial_soc=0.004), 2, [[80.0, 80.0, 0, 0, 0, 0]] * 2000)
    assert s.battery.cutoff
    brown = dataclasses.replace(LIPE.battery, r0_ohm=5.0)
    s = run_pair(dataclasses.replace(LIPE, battery=brown), 2, [[200.0, 200.0, 0, 0, 0, 0]] * 5)
    assert s.battery.cutoff


def test_low_mesh_efficiency_hits_the_backdrive_floor():
    a = LIPE.actuators[0]
    hd = dataclasses.replace(a.harmonic_drive, efficiency_at_rated=(0.3, 0.28, 0.26, 0.22))
    act = dataclasses.replace(a, harmonic_drive=hd)
    s = run_pair(dataclasses.replace(LIPE, actuators=(act,)), 2, gait(1500, 2, 80.0, 2.5, seed=7))
    assert 2.0 - 1.0 / s.gears[0].mesh_efficiency(0.0) < 0.05


def test_unsupplied_standby_raises_the_same_error():
    tiny = dataclasses.replace(LIPE.battery, r0_ohm=60.0)  # max power ~3.6 W < 12 W standby
    msgs = []
    for cls in (ElectricalSystem, MethodComposed):
        with pytest.raises(StepError) as err:
            cls(dataclasses.replace(LIPE, battery=tiny), 2).step(0.0, 0.001)
        msgs.append(str(err.value))
    assert msgs[0] == msgs[1] and "standby" in msgs[0]


def test_source_window_sums_are_identical():
    fast, ref = ElectricalSystem(LIPE, 2), MethodComposed(LIPE, 2)
    rows = gait(500, 2, 90.0, 2.0, seed=8)
    for s in (fast, ref):
        s.start_window()
        for k, row in enumerate(rows):
            s.u[:] = row
            s.step(k * 1e-3, 1e-3)
    wf, wr = fast.end_window(), ref.end_window()
    assert vars(wf) == vars(wr)


def test_compliant_gears_and_three_different_actuators():
    run_pair(LIPE, 2, gait(2000, 2, 100.0, 2.0, seed=3), compliance=True)
    run_pair(MHLRR, 3, gait(2000, 3, 60.0, 3.0, seed=4))
    run_pair(MHLRR, 3, gait(1000, 3, 60.0, 3.0, seed=5), compliance=True)


def test_outputs_equal_what_write_gives_after_a_step():
    s = ElectricalSystem(LIPE, 2)
    for k, row in enumerate(gait(200, 2, 90.0, 2.0, seed=6)):
        s.u[:] = row
        s.step(k * 1e-3, 1e-3)
    y = list(s.y)
    s._write(s._i_b, s._v_bus)
    assert bits(s.y) == bits(y)


def test_non_finite_input_is_rejected_as_before():
    for s in (ElectricalSystem(LIPE, 2), MethodComposed(LIPE, 2)):
        s.u[3] = float("nan")
        with pytest.raises(StepError, match="non-finite input at joint 1"):
            s.step(0.0, 0.001)


class _CountingBattery(Battery):
    __slots__ = ()  # the layout of Battery: the class of a built system's pack can be swapped
    calls: ClassVar[list[str]] = []

    def step(self, i_A: float, h: float, t_amb_degC: float) -> None:
        self.calls.append("step")
        super().step(i_A, h, t_amb_degC)

    def outputs(self):
        self.calls.append("outputs")
        return super().outputs()


def test_a_battery_subclass_is_stepped_through_its_methods(joint_loops):
    # the C step calls Battery's C twins directly (electrical_step.c set_battery), but only
    # for Battery itself: a subclass's overrides run
    s = ElectricalSystem(LIPE, 2)
    ref = ElectricalSystem(LIPE, 2)
    s.battery.__class__ = _CountingBattery
    _CountingBattery.calls.clear()
    for k, row in enumerate(gait(50, 2, 60.0, 1.0, seed=3)):
        s.u[:] = ref.u[:] = row
        s.step(k * 1e-3, 1e-3)
        ref.step(k * 1e-3, 1e-3)
    assert _CountingBattery.calls.count("step") == 50
    assert bits(s.y) == bits(ref.y)
