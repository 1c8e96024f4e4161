"""Harmonic drive parameters: the part file's values (electrical/parts/*.yaml, kind
harmonic_drive), their checks and the quantities derived from the catalogue (no-load
running torque, mesh efficiency).  The model and its equations: electrical/harmonic_drive.py
(not compiled: see electrical/battery_params.py).
"""

from __future__ import annotations

import math
import types
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

from electrical.gear_no_load import NoLoadTorque
from electrical.parameters import ParamSource, check
from exocore.units import RPM as RPM


@dataclass(frozen=True)
class HarmonicDriveParams:
    """Harmonic drive data (sources in the part file, e.g. electrical/parts/hd_size20_160.yaml).

    Catalogue quantities (Harmonic Drive CSG/CSF engineering data; definitions in
    docs/reference.md, harmonic drive): the no-load running torque at the input over speed
    and temperature, the starting torque at the input, the efficiency at rated torque; the
    output bearing and seal friction of the actuator; the gear-and-lubricant thermal node.
    """

    KIND: ClassVar[str] = "harmonic_drive"

    ratio: float
    rated_torque_Nm: float
    repeated_peak_torque_Nm: float
    momentary_peak_torque_Nm: float
    average_torque_limit_Nm: float
    max_average_input_speed_rpm: float
    efficiency_speed_rpm: tuple[float, ...]  # input speeds of the catalogue efficiency table
    efficiency_at_rated: tuple[float, ...]  # overall efficiency at rated output torque
    efficiency_temperature_degC: float  # the table's temperature
    # No-load running torque at the input (catalogue curve, ratio 100, plus the ratio's
    # compensation value): T_NL = T_ref ((n / n_ref) (nu(T) / nu(T_ref)))^e + comp,
    # nu(T) / nu(T_ref) = exp(-beta (T - T_ref)) (electrical/harmonic_drive.py)
    no_load_torque_ref_Nm: float
    no_load_speed_ref_rpm: float
    no_load_temperature_ref_degC: float
    no_load_speed_exponent: float
    no_load_viscosity_coeff_per_K: float
    no_load_ratio_compensation_Nm: float
    starting_torque_input_Nm: float  # static torque at the input to start the output turning
    output_friction_Nm: float  # Coulomb friction at the output (bearing, seals)
    output_viscous_Nms: float  # viscous friction at the output
    friction_velocity_width_rad_s: float
    backdrive_torque_Nm: float  # measured at the actuator output (verification, not used)
    # Gear-and-lubricant temperature node (heated by the gear's losses, to ambient through
    # the housing)
    thermal_capacitance_J_per_K: float
    thermal_conductance_W_per_K: float
    # Torsional compliance (electrical/gear_compliance.py; used when a scenario enables it)
    stiffness_K1_Nm_per_rad: float
    stiffness_K2_Nm_per_rad: float
    stiffness_K3_Nm_per_rad: float
    stiffness_T1_Nm: float  # K1 -> K2 break torque
    stiffness_T2_Nm: float  # K2 -> K3 break torque
    hysteresis_rad: float  # loop width at zero torque
    compliance_damping_ratio: float  # structural damping of the flexspline mode [-]
    wave_generator_inertia_kgm2: float  # input side, turns with the rotor
    part: str = ""
    sources: Mapping[str, ParamSource] = field(
        default_factory=lambda: types.MappingProxyType({}), compare=False, repr=False
    )

    def __post_init__(self) -> None:
        check(self.ratio > 1.0, "ratio must be > 1")
        check(
            0.0
            < self.rated_torque_Nm
            <= self.repeated_peak_torque_Nm
            <= self.momentary_peak_torque_Nm,
            "torque ratings must satisfy 0 < rated <= repeated peak <= momentary peak",
        )
        sp, eff = self.efficiency_speed_rpm, self.efficiency_at_rated
        check(
            len(sp) == len(eff) >= 1,
            "efficiency_speed_rpm and efficiency_at_rated need the same length",
        )
        check(
            all(b > a for a, b in zip(sp, sp[1:], strict=False)),
            "efficiency_speed_rpm must increase strictly",
        )
        check(all(0.0 < e <= 1.0 for e in eff), "efficiency_at_rated values must lie in (0, 1]")
        check(
            min(
                self.no_load_torque_ref_Nm,
                self.starting_torque_input_Nm,
                self.output_friction_Nm,
                self.output_viscous_Nms,
                self.no_load_viscosity_coeff_per_K,
            )
            >= 0.0,
            "no-load, starting and output friction torques and the viscosity coefficient "
            "must be >= 0",
        )
        check(
            self.no_load_speed_ref_rpm > 0.0 and self.no_load_speed_exponent > 0.0,
            "no_load_speed_ref_rpm and no_load_speed_exponent must be > 0",
        )
        check(self.friction_velocity_width_rad_s > 0.0, "friction_velocity_width_rad_s must be > 0")
        check(
            self.thermal_capacitance_J_per_K > 0.0 and self.thermal_conductance_W_per_K > 0.0,
            "thermal_capacitance_J_per_K and thermal_conductance_W_per_K must be > 0",
        )
        check(
            min(self.stiffness_K1_Nm_per_rad, self.stiffness_K2_Nm_per_rad) > 0.0
            and self.stiffness_K3_Nm_per_rad > 0.0,
            "torsional stiffnesses K1, K2, K3 must be > 0",
        )
        check(
            0.0 < self.stiffness_T1_Nm < self.stiffness_T2_Nm,
            "need 0 < stiffness_T1_Nm < stiffness_T2_Nm",
        )
        check(
            self.hysteresis_rad >= 0.0
            and self.compliance_damping_ratio >= 0.0
            and self.wave_generator_inertia_kgm2 >= 0.0,
            "hysteresis_rad, compliance_damping_ratio and wave_generator_inertia_kgm2 must be >= 0",
        )
        self.mesh_efficiency_table()  # the friction must leave a mesh efficiency <= 1

    def no_load_torque_Nm(self, input_rpm: float, t_degC: float) -> float:
        """Input torque to run the gear without load at |input_rpm| and lubricant
        temperature t_degC [N*m] (class docstring; electrical/gear_no_load.py)."""
        law = self.no_load_law()
        return law.torque(abs(input_rpm) / self.no_load_speed_ref_rpm, law.viscosity_factor(t_degC))

    def no_load_law(self) -> NoLoadTorque:
        """The no-load torque law with this part's values (electrical/gear_no_load.py)."""
        return NoLoadTorque(
            self.no_load_torque_ref_Nm,
            self.no_load_speed_exponent,
            self.no_load_viscosity_coeff_per_K,
            self.no_load_temperature_ref_degC,
            self.no_load_ratio_compensation_Nm,
            self.starting_torque_input_Nm,
        )

    def output_friction_at(self, omega_out_abs: float) -> float:
        """Output-side friction magnitude at |omega_out| [N*m] (outside the tanh zone)."""
        return self.output_friction_Nm + self.output_viscous_Nms * omega_out_abs

    def mesh_efficiency_table(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(input speeds [rad/s], mesh efficiencies) derived from the catalogue table.

        At rated output torque T_r the catalogue efficiency eta_cat = T_r / (N tau_in) with
        N tau_in = (T_r + F_out) / eta_m + N T_NL (the no-load torque at the table's
        temperature, the output friction F_out): so
        eta_m = (T_r + F_out) / (T_r / eta_cat - N T_NL) -- the no-load loss counted once.
        """
        n, tr = self.ratio, self.rated_torque_Nm
        t_c = self.efficiency_temperature_degC
        w_in = tuple(s * RPM for s in self.efficiency_speed_rpm)
        eta = []
        for s, e in zip(self.efficiency_speed_rpm, self.efficiency_at_rated, strict=True):
            f_in = n * self.no_load_torque_Nm(s, t_c)
            f_out = self.output_friction_at(s * RPM / n)
            rest = tr / e - f_in
            eta.append((tr + f_out) / rest if rest > 0.0 else math.inf)
        bad = [
            (s, round(x, 4)) for s, x in zip(self.efficiency_speed_rpm, eta, strict=True) if x > 1.0
        ]
        check(
            not bad,
            f"the no-load and output friction are too large for the catalogue efficiency: "
            f"derived mesh efficiency > 1 at (rpm, eta) {bad}; lower them",
        )
        return w_in, tuple(eta)
