"""Do a LIPE run's motor operating points fit the EC 90 flat's envelope at the cutoff voltage?

    python bench/lipe_motor_envelope.py RUN.mcap [--after S]

The envelope is the drive's own limit (electrical/drive.py): |R i + k omega| <= m V and
|i| <= the peak current, here with V = the pack's cutoff voltage (7 x 3.3 V = 23.1 V,
electrical/parts/lipo_7s_10ah.yaml) minus the largest sag the run measured (max of
v_ocv - v_bus: the pack's internal drop under the run's own load), R the terminal resistance
at the recorded winding temperature, k = 1 / speed constant, m the drive's maximum modulation
(electrical/parts/lipe_hip_drive.yaml).  Motoring (R i and k omega of the same sign) is the
binding quadrant; a point outside means the same gait on a nearly empty pack would lose
torque or speed (the drive saturates).  Prints the share of samples outside, the worst point
(its speed and torque at the motor) and the margin; exit status 1 when any sample is outside.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from cosim.results import RunData, read_run  # noqa: E402
from electrical.battery_params import BatteryParams  # noqa: E402
from electrical.drive_params import DriveParams  # noqa: E402
from electrical.motor_params import MotorParams  # noqa: E402
from electrical.parameters import load_part  # noqa: E402

PARTS = ROOT / "electrical" / "parts"


def envelope(path: Path | RunData, after_s: float = 0.0) -> dict:
    """The envelope's figures of a run (its MCAP file, or the run as read)."""
    motor = load_part(PARTS / "ec90flat_24v.yaml", MotorParams)
    drive = load_part(PARTS / "lipe_hip_drive.yaml", DriveParams)
    batt = load_part(PARTS / "lipo_7s_10ah.yaml", BatteryParams)
    run = path if isinstance(path, RunData) else read_run(path)
    m, b = run.topics["motors"], run.topics["battery"]
    sel = m.t_s >= after_s
    sag = float(np.max((b.column("v_ocv") - b.column("v_bus"))[b.t_s >= after_s]))
    v_cut = batt.cutoff_cell_V * batt.cells_in_series
    v_env = drive.max_modulation * (v_cut - sag)
    k = 60.0 / (2.0 * math.pi * motor.speed_constant_rpm_per_V)
    out: dict = {"v_cutoff_V": v_cut, "sag_V": sag, "v_envelope_V": v_env, "joints": {}}
    for name in ("hip_l", "hip_r"):
        w = m.column(f"omega_motor_{name}")[sel]
        i = m.column(f"i_motor_{name}")[sel]
        tw = m.column(f"t_winding_degC_{name}")[sel]
        r = motor.terminal_resistance_ohm * (
            1.0 + motor.copper_temp_coeff_per_K * (tw - motor.resistance_reference_degC)
        )
        v_need = np.abs(r * i + k * w)  # terminal voltage the point needs
        margin_v = v_env - v_need
        margin_i = drive.current_peak_A - np.abs(i)
        outside = (margin_v < 0.0) | (margin_i < 0.0)
        j = int(np.argmin(margin_v))
        out["joints"][name] = {
            "outside_share": float(outside.mean()),
            "worst_omega_rad_s": float(w[j]),
            "worst_torque_Nm": float(i[j] * motor.torque_constant_Nm_per_A),
            "worst_voltage_margin_V": float(margin_v[j]),
            "max_abs_omega_rad_s": float(np.max(np.abs(w))),
            "max_abs_current_A": float(np.max(np.abs(i))),
        }
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--after", type=float, default=0.0, help="ignore samples before S s")
    a = ap.parse_args(argv)
    e = envelope(a.run, a.after)
    print(
        f"envelope: m x (cutoff {e['v_cutoff_V']:.2f} V - measured sag {e['sag_V']:.2f} V)"
        f" = {e['v_envelope_V']:.2f} V at the motor terminals"
    )
    bad = False
    for name, j in e["joints"].items():
        bad |= j["outside_share"] > 0.0
        print(
            f"  {name}: outside {100 * j['outside_share']:.2f} % of samples; worst point "
            f"{j['worst_omega_rad_s']:.0f} rad/s, {j['worst_torque_Nm']:.3f} N m at the motor "
            f"(margin {j['worst_voltage_margin_V']:+.2f} V); max |omega| "
            f"{j['max_abs_omega_rad_s']:.0f} rad/s, max |i| {j['max_abs_current_A']:.1f} A"
        )
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
