"""The no-load running torque of a strain-wave gear over speed and lubricant temperature.

One source of the law: the part's parameters build it (electrical/harmonic_drive_params.py
``HarmonicDriveParams.no_load_law``, which also derives the catalogue mesh efficiency with
it) and the gear model evaluates it every step (electrical/harmonic_drive.py).  Compiled with
the per-step modules (exocore/native.py), so it holds plain floats, not the uncompiled
parameter dataclass.  Equations and their sources: electrical/harmonic_drive_params.py.
"""

from __future__ import annotations

import math


class NoLoadTorque:
    """T_NL(x, T) = max(T_start, T_ref x^e nu_e(T) + comp) [N*m at the input], with x the
    input speed over the catalogue's reference speed and nu_e(T) = exp(-beta e (T - T_ref))
    the lubricant's viscosity factor (its viscosity falls exponentially with temperature)."""

    def __init__(
        self,
        torque_ref_Nm: float,
        speed_exponent: float,
        viscosity_coeff_per_K: float,
        temperature_ref_degC: float,
        ratio_compensation_Nm: float,
        starting_torque_Nm: float,
    ) -> None:
        self.torque_ref_Nm = torque_ref_Nm
        self.speed_exponent = speed_exponent
        self.viscosity_coeff_per_K = viscosity_coeff_per_K
        self.temperature_ref_degC = temperature_ref_degC
        self.ratio_compensation_Nm = ratio_compensation_Nm
        self.starting_torque_Nm = starting_torque_Nm

    def viscosity_factor(self, t_degC: float) -> float:
        """(nu(T) / nu(T_ref))^e = exp(-beta e (T - T_ref))."""
        return math.exp(
            -self.viscosity_coeff_per_K * self.speed_exponent * (t_degC - self.temperature_ref_degC)
        )

    def torque(self, x: float, nu_e: float) -> float:
        """T_NL at the speed ratio x = n / n_ref >= 0 and the temperature factor nu_e: below
        the speed where the catalogue curve falls under the starting torque, the breakaway
        holds."""
        t = self.torque_ref_Nm * x**self.speed_exponent * nu_e if x > 0.0 else 0.0
        t += self.ratio_compensation_Nm
        return t if t > self.starting_torque_Nm else self.starting_torque_Nm
