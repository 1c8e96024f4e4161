# LIPE on its treadmill endurance rig (docs/reference.md, LIPE): 60 s of continuous walking at
# 0.6 m/s, the quick scenario with the MHLRR-style adaptive iterative learning controller
# swapped in (controller/adaptive_ilc.py; same gait, PD gains and limits, plus the learned
# per-phase term delta sgn(e')).  Learning gain tuned on this rig (2026-12-13, 60 s runs,
# per-cycle RMS hip error, first -> last of 25 strides; PD alone 65-77 mrad):
#   gamma  5, delta_max 30: 69.4 -> 51.6 mrad, still falling     <- used here
#   gamma 10, delta_max 15: 69.4 -> 54.9 (levels off at delta_max)
#   gamma 20, delta_max 30 (the FMU default): 69.4 -> 49.5 after 10 strides, then up to 56
#   gamma 20, delta_max 60: 69.4 -> 49.8, then up to 73.8 and a 123 N*m peak (too much)
name: lipe_treadmill_ilc
description: >
  LIPE exoskeleton on the passive 70 kg test platform, pelvis held by the shelf fixture
  tilted forward 12 deg, walking on a treadmill at 0.6 m/s for 60 s.
device: lipe
dummy: {mass_kg: 70}            # rig set to 70 kg (adjustable 50-100 kg)
controller:
  fmu: adaptive_ilc            # shipped controller name, or a path to your own .fmu
  # The rig's gait of lipe_treadmill_quick.yaml (docs/decisions.md, "The rig's gait: a
  # step, a swing time, a belt"; the comments there say why each value).
  parameters: {kp: 400.0, kd: 60.0, tau_max: 120.0, tau_max_backdrive: 85.0, inertia_ff_kgm2: 8.0,
               swing_peak_fraction: 0.62, swing_overshoot: 0.59, swing_start_slope: 0.3,
               swing_end_slope: 1.0, gamma: 5.0}
gait: {speed_mps: 0.6, cadence_spm: 59.1, stance_fraction: 0.384, ramp_s: 3.0, start: step}  # as lipe_treadmill_quick.yaml
duration_s: 60
step_s: 0.001
recording: {rate_hz: 100}       # -> results/lipe_treadmill_quick.mcap
can: {bitrate_bps: 1000000, sample_offset_s: 0.0004, command_timeout_s: 0.01}
electrical: {ambient_degC: 25, initial_soc: 1.0}
checks:
  - {name: soc_end, signal: battery.soc, reduce: final, min: 0.98}
  # load side (the output sensor, docs/decisions.md "Torque checks apply to the load side"):
  # the rig gait slams the swing knee into its lock and the rotor jolts the gear, 330-370 N m
  # per stride -- a WARN until the rig gait (issue 20) avoids the impact
  - {name: hip_torque_repeated_peak, signal: joints.tau_joint, reduce: max_abs, max: 120.0,
     severity: warn}
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
  - {name: bus_load, signal: bus.load, reduce: max, max: 0.8}
  - {name: tracking_learned, signal: controller.rms_error, reduce: final, max: 0.06}
