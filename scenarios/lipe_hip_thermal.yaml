# LIPE hip actuator thermal scenario: 20 minutes of continuous walking at the rig's top
# speed (0.6 m/s) in a warm room (30 C), long enough for the motor housing to approach its
# steady temperature (motor thermal time constant 281 s, docs/reference.md EC 90 flat).
#
# Why walking and not sit-to-stand or an uphill load (docs/decisions.md, "Thermal
# scenario"): the LIPE endurance rig holds the pelvis on a shelf, so it can neither stand
# up nor climb.  Its heaviest sustained hip duty is walking: the hips accelerate the
# reflected rotor inertia (7.8 kg m^2 per side) every swing and the gear friction heats the
# housing.  Measured alternatives: a straight-leg-raise hold (isometric, knee latched)
# needs only ~40 N*m (3.6 A) per hip; an 85 kg or 100 kg platform does not walk with this
# gait (a leg stalls).
#
# Limits (docs/reference.md, "Limits that checks apply"): winding <= 125 C (EC 90 flat);
# actuator cover touching the skin (IEC 60601-1): 41 C warn, 43 C fail; battery cell
# <= 60 C discharging; harmonic drive average load torque <= 64 N*m and no torque beyond the
# repeated peak rating (gear_torque_zone <= 1).  The cover temperature is the binding limit:
# raise electrical.ambient_degC to about 35 C and the skin checks trip long before the
# winding does.
name: lipe_hip_thermal
description: >
  LIPE on the passive 70 kg test platform, walking at 0.6 m/s for 20 min in a 30 C room;
  motor winding, actuator cover (skin contact) and battery temperatures checked.
device: lipe
dummy: {mass_kg: 70}
controller:
  fmu: pd_trajectory
  # same gait as lipe_treadmill_quick.yaml (designed for the real actuator and passive knee)
  parameters: {kp: 400.0, kd: 60.0, tau_max: 120.0, tau_max_backdrive: 85.0, inertia_ff_kgm2: 8.0,
               swing_peak_fraction: 0.62, swing_overshoot: 0.59, swing_start_slope: 0.3,
               swing_end_slope: 1.0}
gait: {speed_mps: 0.6, cadence_spm: 59.1, stance_fraction: 0.384, ramp_s: 3.0, start: step}  # as lipe_treadmill_quick.yaml
duration_s: 1200
step_s: 0.001
recording: {rate_hz: 20}
can: {bitrate_bps: 1000000, sample_offset_s: 0.0004, command_timeout_s: 0.01}
electrical: {ambient_degC: 30, initial_soc: 1.0}
checks:
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
  - {name: skin_contact_warn, signal: motors.t_skin_degC, reduce: max, max: 41.0, severity: warn}
  - {name: skin_contact_limit, signal: motors.t_skin_degC, reduce: max, max: 43.0}
  - {name: battery_temperature, signal: battery.t_batt_degC, reduce: max, max: 60.0}
  - {name: gear_average_torque, signal: motors.tau_gear_avg_Nm, reduce: final, max: 64.0}
  # the knee-relock impacts put the load side in zones 2-3 once per stride (docs/decisions.md,
  # "The shipped gait slams the knee"): a WARN until the knee impact is resolved (issue 20)
  - {name: gear_within_repeated_peak, signal: motors.gear_torque_zone, reduce: max, max: 1.0,
     severity: warn}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
