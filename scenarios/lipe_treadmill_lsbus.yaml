# LIPE on its treadmill endurance rig (docs/reference.md, LIPE): the quick walk with the
# controller that talks CAN itself -- pd_trajectory's FMI 3.0 build with an FMI-LS-BUS CAN
# terminal (fmus/pd_trajectory_lsbus/): it decodes the drives' DriveFeedback frames and
# encodes its DriveCommand frames (packing generated from canbus/dbc/lipe.dbc), exocosim is
# its bus simulation (cosim/ls_bus_controller.py).  One line differs from the quick
# scenario (controller.fmu); the run equals the contract build's record for record
# (tests/cosim/test_master_ls_bus.py).
name: lipe_treadmill_lsbus
description: >
  LIPE exoskeleton on the passive 70 kg test platform, pelvis held by the shelf fixture
  tilted forward 12 deg, walking on a treadmill at 0.6 m/s for 60 s.
device: lipe
dummy: {mass_kg: 70}            # rig set to 70 kg (adjustable 50-100 kg)
controller:
  fmu: pd_trajectory_lsbus_fmi3  # FMI-LS-BUS: the controller is its own CAN node
  # The rig's gait of lipe_treadmill_quick.yaml (docs/decisions.md, "The rig's gait: a
  # step, a swing time, a belt"; the comments there say why each value).
  parameters: {kp: 400.0, kd: 60.0, tau_max: 120.0, tau_max_backdrive: 85.0, inertia_ff_kgm2: 8.0,
               swing_peak_fraction: 0.62, swing_overshoot: 0.59, swing_start_slope: 0.3,
               swing_end_slope: 1.0}
gait: {speed_mps: 0.6, cadence_spm: 59.1, stance_fraction: 0.384, ramp_s: 3.0, start: step}  # as lipe_treadmill_quick.yaml
duration_s: 60
step_s: 0.001
recording: {rate_hz: 100}       # -> results/lipe_treadmill_lsbus.mcap
can: {bitrate_bps: 1000000, sample_offset_s: 0.0004, command_timeout_s: 0.01}
electrical: {ambient_degC: 25, initial_soc: 1.0}
checks:
  - {name: soc_end, signal: battery.soc, reduce: final, min: 0.98}
  # load side (the output sensor, docs/decisions.md "Torque checks apply to the load side"):
  # the rig gait slams the swing knee into its lock and the rotor jolts the gear, ~250 N m
  # per stride -- a WARN until the rig gait (issue 20) avoids the impact
  - {name: hip_torque_repeated_peak, signal: joints.tau_joint, reduce: max_abs, max: 120.0,
     severity: warn}
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
  - {name: bus_load, signal: bus.load, reduce: max, max: 0.8}
