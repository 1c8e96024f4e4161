# LIPE posture transfer (docs/reference.md, LIPE; docs/lipe_sit_stand.md): a 70 kg, 1.75 m
# wearer (Winter's segments) with two forearm crutches sits on a chair, stands up and sits
# down again.  Sit-to-stand and stand-to-sit in three stages each (upper-limb support, knee
# extension / flexion, straighten up); the hip servo intervenes a stage earlier and exits a
# stage later than the knees' gas springs (Shuangshan 310-100N, position limiter closed).
name: lipe_sit_stand
description: >
  LIPE with a 70 kg, 1.75 m wearer on a chair and two crutches: sit-to-stand at 1 s, stand
  at 6 s, stand-to-sit at 8 s, seated from 13 s; posture_transfer controller (three-stage hip
  reference, PD), knees passive with the gas spring.
device: lipe_sit_stand
wearer: {mass_kg: 70, height_m: 1.75}
controller:
  fmu: posture_transfer
  mode: 0            # 0 no request, 1 stand up, 2 sit down (the crutch buttons)
  parameters: {}     # the FMU's defaults (fmus/posture_transfer/variables.py)
events:
  - {at_s: 1.0, action: set_mode, value: 1}   # right button: stand up
  - {at_s: 8.0, action: set_mode, value: 2}   # left button: sit down
duration_s: 14.0
step_s: 0.001
recording: {rate_hz: 100}
can: {bitrate_bps: 1000000, sample_offset_s: 0.0004, command_timeout_s: 0.01}
electrical: {ambient_degC: 25, initial_soc: 1.0}
checks:
  # the actuator's torque zones (electrical/parts/hd_size20_160.yaml, CSG-20-160: rated 52,
  # repeated peak 120, momentary 191 N*m; zone 0 rated, 1 repeated peak, 2 momentary, 3
  # beyond) on the load side (the output sensor, docs/decisions.md "Torque checks apply to the
  # load side"): a posture transfer stays in the rated zone, within LIPE's 73.12 N*m nominal
  # output torque (docs/reference.md) and the gear's 64 N*m average
  - {name: gear_within_rated, signal: motors.gear_torque_zone, reduce: max, max: 0.0}
  - {name: hip_torque_rated, signal: joints.tau_joint, reduce: max_abs, max: 52.0}
  - {name: hip_torque_lipe_nominal, signal: joints.tau_joint, reduce: max_abs, max: 73.12}
  - {name: gear_average_torque, signal: motors.tau_gear_avg_Nm, reduce: final, max: 64.0}
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
  - {name: bus_load, signal: bus.load, reduce: max, max: 0.8}
  # the knee range: seated near 100 deg, standing straight (< 5 deg, as the walk's locked
  # knee), inside LIPE's 0..120 deg
  - {name: knee_within_rom_l, signal: joints.q_knee_l, reduce: max, max: 2.0944}
  - {name: knee_within_rom_r, signal: joints.q_knee_r, reduce: max, max: 2.0944}
  - {name: knee_not_hyperextended, signal: joints.q_knee_l, reduce: min, min: -0.0175}
  - {name: knee_straight_standing, signal: contact.standing_knee, reduce: max_abs, max: 0.0873}
  - {name: seated_again_knee, signal: joints.q_knee_l, reduce: min, min: 1.5708, after_s: 13.0}
  # the model's own assumptions (the feet are pinned to the floor): they stay loaded (the
  # floor's normal force under the sole, the foot's own weight included, > 0), and the
  # crutches only push
  - {name: feet_stay_loaded, signal: contact.foot_fn, reduce: min, min: 0.0}
  - {name: crutches_only_push, signal: contact.crutch_fn, reduce: min, min: 0.0}
  # ... and do not slide: |tangential| / normal within a sole's friction (mu 0.8, LIPE_YAML
  # contact); measured 0.63 at the seat landing of the stand-to-sit (11.7 s), where the held
  # gas spring pushes the shanks forward (docs/lipe_sit_stand.md)
  - {name: feet_do_not_slide, signal: contact.foot_friction_use, reduce: max, max: 0.8}
  - {name: gas_spring_within_stroke, signal: contact.gas_compression, reduce: max, max: 0.110}
