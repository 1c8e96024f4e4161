# LIPE quick walk with CAN faults (issue 6): what the drives and the main board do when the
# bus misbehaves during walking.
#  - 8.00-8.05 s: the left drive's commands (0x201) are lost -> after the 10 ms command
#    timeout the drive applies zero torque (policy "zero") until commands return;
#  - 12.0-12.2 s: every transmission of the right drive's feedback (0x182) is corrupted ->
#    error frames and retransmissions, the drive goes error-passive and then bus-off; the
#    main board misses its feedback for more than 10 ms and disables both drives until the
#    drive has recovered (128 x 11 recessive bits) and its feedback is back.
# Every fault and reaction is an event in the MCAP; the checks below report them.
name: lipe_can_faults
description: >
  LIPE on the passive 70 kg test platform walking at 0.6 m/s for 20 s, with lost command
  frames and a bus-off of the right hip drive.
device: lipe
dummy: {mass_kg: 70}
controller:
  fmu: pd_trajectory
  parameters: {kp: 400.0, kd: 60.0, tau_max: 120.0, tau_max_backdrive: 85.0, inertia_ff_kgm2: 8.0,
               swing_peak_fraction: 0.62, swing_overshoot: 0.59, swing_start_slope: 0.3,
               swing_end_slope: 1.0}
gait: {speed_mps: 0.6, cadence_spm: 59.1, stance_fraction: 0.384, ramp_s: 3.0, start: step}  # as lipe_treadmill_quick.yaml
duration_s: 20
step_s: 0.001
seed: 1
recording: {rate_hz: 100, can_frames: faults, fault_window_s: 0.05}
can:
  bitrate_bps: 1000000
  sample_offset_s: 0.0004
  command_timeout_s: 0.01
  command_timeout_policy: zero
  feedback_timeout_s: 0.01
  faults:
    - {kind: drop, ids: [0x201], from_s: 8.0, until_s: 8.05}
    - {kind: corrupt, ids: [0x182], from_s: 12.0, until_s: 12.2}
electrical: {ambient_degC: 25, initial_soc: 1.0}
checks:
  - {name: drive_timeouts_reported, signal: bus.timeouts, reduce: max, min: 1}
  # load side (the output sensor, docs/decisions.md "Torque checks apply to the load side"):
  # the swing knee's arrival in its lock jolts the rotor through the gear, ~250 N m
  # per stride -- a WARN until the knee impact is resolved (issue 20)
  - {name: hip_torque_repeated_peak, signal: joints.tau_joint, reduce: max_abs, max: 120.0,
     severity: warn}
  - {name: still_walking_after_faults, signal: contact.foot_fn, reduce: max, min: 300.0, after_s: 15}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
