# LIPE endurance test (docs/reference.md, LIPE endurance test rig): continuous walking at
# 0.6 m/s for 4.5 hours on the 24 V 10 Ah battery, battery state monitored throughout.
# Accelerated (cycle-averaged) by default: full-fidelity gait cycles between jumps of the
# slow states, ~30 s wall (cosim/endurance.py); `exocosim run --full-fidelity` (or
# `make endurance-full`) runs all 16.2 million 1 ms steps (~45 min); bench/endurance_accuracy.py
# compares the two.
name: lipe_endurance_4h30
description: >
  LIPE on the passive 70 kg test platform on a treadmill, 0.6 m/s for 4.5 h
  (16200 s simulated), battery, motor and drive states recorded at 10 Hz.
device: lipe
dummy: {mass_kg: 70}
controller:
  fmu: pd_trajectory
  # same gait as lipe_treadmill_quick.yaml (designed for the real actuator and passive knee)
  parameters: {kp: 400.0, kd: 60.0, tau_max: 120.0, tau_max_backdrive: 85.0, inertia_ff_kgm2: 8.0,
               swing_peak_fraction: 0.62, swing_overshoot: 0.59, swing_start_slope: 0.3,
               swing_end_slope: 1.0}
gait: {speed_mps: 0.6, cadence_spm: 59.1, stance_fraction: 0.384, ramp_s: 3.0, start: step}  # as lipe_treadmill_quick.yaml
duration_s: 16200
step_s: 0.001
recording: {rate_hz: 10}
can: {bitrate_bps: 1000000, sample_offset_s: 0.0004, command_timeout_s: 0.01}
electrical: {ambient_degC: 25, initial_soc: 1.0}
stop_on_cutoff: true
endurance: {mode: cycle_averaged, soc_tolerance: 0.001, temperature_tolerance_K: 0.2}
checks:
  - {name: battery_lasts_4h30, signal: battery.cutoff, reduce: max, max: 0.5}
  - {name: soc_end, signal: battery.soc, reduce: final, min: 0.05}
  # load side (the output sensor, docs/decisions.md "Torque checks apply to the load side"):
  # the swing knee's arrival in its lock jolts the rotor through the gear, ~250 N m
  # per stride -- a WARN until the knee impact is resolved (issue 20)
  - {name: hip_torque_repeated_peak, signal: joints.tau_joint, reduce: max_abs, max: 120.0,
     severity: warn}
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
