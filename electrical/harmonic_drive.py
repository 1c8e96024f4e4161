"""Harmonic drive: no-load running torque over speed and temperature, load-dependent mesh
loss with its power-flow direction, output friction, the gear's temperature.

All torques in joint-side units (input torques times the ratio N), flexion positive,
w = output (joint) speed, s = tanh(w / w_reg) (regularised sign)::

    F_in(w)  = N T_NL(|N w|, T_gear) s     no-load running torque at the input (catalogue)
    F_out(w) = tau_c s + b w               output bearing and seals
    T_m      = torque into the mesh        (motor shaft torque N tau_shaft, minus the rotor
                                            and wave generator's inertial torque, minus F_in)
    M        = torque out of the mesh      M = eta_m T_m             mesh input drives
                                           T_m = eta_b M             output drives
    tau_out  = M - F_out(w)                torque on the load (what the output sensor reads)

**No-load running torque** (Harmonic Drive CSG/CSF catalogue, "no-load running torque":
input torque with no load, per input speed, temperature curves for ratio 100 plus a
compensation value per ratio)::

    T_NL(n, T) = max(T_start, T_ref ((n / n_ref) exp(-beta (T - T_ref)))^e + comp)

the churning / drag form of Palmgren (drag ~ (viscosity x speed)^(2/3); e = 2/3) with the
lubricant's viscosity falling exponentially with temperature (beta), anchored at the
catalogue's point (size 20: 16 N cm at 3500 rpm, 20 C); below the speed where it falls
under the starting torque T_start, the breakaway torque holds.  Values and their ranges:
the part file.

**Mesh loss** (load-dependent part of the catalogue efficiency): eta_m is derived so that at
rated torque T_NL and the mesh loss reproduce the catalogue efficiency (no-load loss counted
once; electrical/harmonic_drive_params.py mesh_efficiency_table), interpolated in input
speed.  The light-load efficiency then follows from T_NL instead of being multiplied on top.
Backdriving: a mesh with friction angle rho at lead angle lambda has eta_f = tan(lambda) /
tan(lambda + rho) forward and eta_b = tan(lambda - rho) / tan(lambda) backward, i.e.
eta_b = 2 - 1 / eta_f to first order in rho (Shigley, power screws / worm gears), floored at
0.05; harmonic drive catalogues only say that it is lower: an engineering estimate.

**Which torque is known** (docs/decisions.md, "The rotor before the gear"):

- a rigid gear (:meth:`HarmonicDrive.output_torque`): the mechanics carries the rotor's
  reflected inertia on the joint; T_m uses the joint acceleration of the previous step, and
  the mesh loss is taken from the *driving* side's torque: (1 - eta_m) |T_m| when the input
  drives, (1 - eta_b) |M_prev| (the mesh output torque measured over the previous step) when
  the load drives.  Both loop gains are below 1 -- (1 - eta_m) J_R / J and (1 - eta_b)
  J_L / J with J = J_L + J_R -- for every efficiency down to the floor; the loss taken as
  (1 / eta_b - 1) |T_m| instead would have a loop gain of up to 19 J_R / J.
- a compliant gear (:meth:`HarmonicDrive.input_torque`, electrical/gear_compliance.py): M is
  the flexspline torque, a state; T_m follows from it exactly.

In the tanh zone the mesh relations are blended with |s| (lossless at w = 0), so that the
torque is continuous through zero speed.  The loss power (F_in + T_m - M + F_out) w >= 0.

**Temperature**: one node for the gear and its lubricant, heated by the gear's loss and
connected to ambient through the housing (:class:`electrical.thermal.FirstOrderThermal`;
capacitance and conductance are estimates in the part file); T_gear sets T_NL.

The torque ratings are reported, not enforced (the gear does not saturate at them):
:meth:`HarmonicDrive.torque_zone` classifies a torque as 0 (<= rated), 1 (<= repeated peak),
2 (<= momentary peak) or 3 (beyond), and :class:`AverageTorque` is the catalogue's average
load torque T_av = (sum |n_i| t_i |T_i|^3 / sum |n_i| t_i)^(1/3) (n = input speed; Harmonic
Drive CSG/CSF catalogue, "checking the average load torque") to compare with the limit for
average torque.
"""

from __future__ import annotations

import math
from bisect import bisect_right

from electrical.gear_no_load import NoLoadTorque
from electrical.harmonic_drive_params import RPM as RPM
from electrical.harmonic_drive_params import HarmonicDriveParams
from electrical.thermal import FirstOrderThermal

ETA_FLOOR = 0.05  # lowest backdriving mesh efficiency


class HarmonicDrive:
    """Strain-wave gear between motor shaft and joint; its state is the gear temperature."""

    def __init__(self, params: HarmonicDriveParams, t_amb_degC: float = 25.0):
        p = params
        self.p = p
        self.ratio = p.ratio
        self._w, self._eta = p.mesh_efficiency_table()
        self._tc = p.output_friction_Nm
        self._b = p.output_viscous_Nms
        self._wreg = p.friction_velocity_width_rad_s
        self._n_ref = p.no_load_speed_ref_rpm * RPM  # [rad/s at the input]
        self._no_load: NoLoadTorque = p.no_load_law()
        self.thermal = FirstOrderThermal(
            p.thermal_capacitance_J_per_K, p.thermal_conductance_W_per_K, t_amb_degC
        )
        self._t_nu = -1e9  # temperature of the cached viscosity factor
        self._nu_e = 1.0  # exp(-beta (T - T_ref)) ** e at that temperature

    @property
    def t_degC(self) -> float:
        return self.thermal.t_degC

    def reset(self, t_degC: float) -> None:
        self.thermal.t_degC = t_degC

    def backdrive_efficiency(self, omega_in_abs: float) -> float:
        """Backdriving mesh efficiency 2 - 1 / eta_m (module docstring), >= ETA_FLOOR."""
        return max(2.0 - 1.0 / self.mesh_efficiency(omega_in_abs), ETA_FLOOR)

    def torque_zone(self, tau_abs: float) -> int:
        """0 <= rated, 1 <= repeated peak, 2 <= momentary peak, 3 beyond (catalogue ratings)."""
        p = self.p
        if tau_abs <= p.rated_torque_Nm:
            return 0
        if tau_abs <= p.repeated_peak_torque_Nm:
            return 1
        return 2 if tau_abs <= p.momentary_peak_torque_Nm else 3

    def mesh_efficiency(self, omega_in_abs: float) -> float:
        """Mesh efficiency at input speed |omega_in| [rad/s] (linear, held at the table ends)."""
        w, eta = self._w, self._eta
        if omega_in_abs <= w[0]:
            return eta[0]
        if omega_in_abs >= w[-1]:
            return eta[-1]
        k = bisect_right(w, omega_in_abs) - 1
        return eta[k] + (eta[k + 1] - eta[k]) * (omega_in_abs - w[k]) / (w[k + 1] - w[k])

    def no_load_torque(self, omega_in_abs: float) -> float:
        """T_NL at |omega_in| [rad/s] and the present gear temperature [N*m at the input]."""
        t = self.thermal.t_degC
        if t != self._t_nu:  # the temperature moves slowly: one exp per change
            self._t_nu = t
            self._nu_e = self._no_load.viscosity_factor(t)
        return self._no_load.torque(omega_in_abs / self._n_ref, self._nu_e)

    def input_friction(self, w: float) -> float:
        """F_in(w): the no-load torque in joint-side units, signed like w (module docstring)."""
        n = self.ratio
        return n * self.no_load_torque(abs(n * w)) * math.tanh(w / self._wreg)

    def output_friction(self, w: float) -> float:
        """F_out(w): output bearing and seals, signed like w."""
        return self._tc * math.tanh(w / self._wreg) + self._b * w

    def output_torque(self, t_mesh: float, w: float, m_prev: float) -> float:
        """Rigid gear: the mesh output torque M for the mesh input T_m = ``t_mesh`` at joint
        speed w; ``m_prev`` = M over the previous step (used when the load drives)."""
        s = math.tanh(w / self._wreg)
        a = abs(s)
        if t_mesh * w >= 0.0:  # the input drives: the loss from T_m
            return t_mesh - (1.0 - self.mesh_efficiency(abs(self.ratio * w))) * t_mesh * a
        eta_b = self.backdrive_efficiency(abs(self.ratio * w))
        return t_mesh - (1.0 - eta_b) * abs(m_prev) * s

    def input_torque(self, m: float, w: float) -> float:
        """Compliant gear: the mesh input torque T_m that carries the mesh output M = ``m``
        (the flexspline torque) at speed w -- the exact inverse of the mesh relations."""
        a = abs(math.tanh(w / self._wreg))
        if m * w >= 0.0:  # the input drives
            return m / (1.0 - (1.0 - self.mesh_efficiency(abs(self.ratio * w))) * a)
        return m * (1.0 - (1.0 - self.backdrive_efficiency(abs(self.ratio * w))) * a)

    def steady_output_torque(self, tau_shaft: float, w: float) -> float:
        """Joint torque for the motor shaft torque ``tau_shaft`` [N*m at the motor] at a
        steady joint speed w (no rotor acceleration): F_in, the mesh at its fixed point,
        F_out.  For checks against catalogue and measured values."""
        t_m = self.ratio * tau_shaft - self.input_friction(w)
        a = abs(math.tanh(w / self._wreg))
        if t_m * w >= 0.0:
            m = t_m * (1.0 - (1.0 - self.mesh_efficiency(abs(self.ratio * w))) * a)
        else:
            m = t_m / (1.0 - (1.0 - self.backdrive_efficiency(abs(self.ratio * w))) * a)
        return m - self.output_friction(w)

    def friction_slope(self, t_mesh_max: float) -> float:
        """Largest d(loss torque) / dw at w = 0 for |T_m| <= t_mesh_max [N*m*s/rad]: the
        friction terms and the mesh blend, (N T_start + tau_c + (1 - eta_b) T) / w_reg + b."""
        k = 1.0 - self.backdrive_efficiency(0.0)
        return (
            self.ratio * self.no_load_torque(0.0) + self._tc + k * t_mesh_max
        ) / self._wreg + self._b

    def step_thermal(self, p_loss_W: float, t_amb_degC: float, h: float) -> None:
        self.thermal.step(p_loss_W, t_amb_degC, h)


class AverageTorque:
    """Running catalogue average load torque of a harmonic drive (module docstring)::

        T_av = (sum |n| h |T|^3 / sum |n| h)^(1/3)

    weighted by the input speed |n| (a gear at rest wears nothing); 0 before it has turned.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self._num = 0.0
        self._den = 0.0

    def add(self, tau_Nm: float, omega_in_abs: float, h: float) -> None:
        w = omega_in_abs * h
        t = abs(tau_Nm)
        self._num += w * t * t * t
        self._den += w

    @property
    def sums(self) -> tuple[float, float]:
        """(sum |n| h |T|^3, sum |n| h) so far: what an accelerated run extrapolates."""
        return self._num, self._den

    def add_sums(self, num: float, den: float) -> None:
        """Add sums measured elsewhere (cosim/endurance.py: a jump over many cycles)."""
        self._num += num
        self._den += den

    @property
    def value_Nm(self) -> float:
        return (self._num / self._den) ** (1.0 / 3.0) if self._den > 0.0 else 0.0
