# LIPE (IEEE TNSRE 2021) worn by a Winter body for posture transfer: sit-to-stand and back
# on a chair with two forearm crutches.  Read by mechanics.lipe_sit_stand.LipeSitStandParams
# .from_yaml(path, wearer_mass_kg, wearer_height_m); decisions in docs/lipe_sit_stand.md.
# Every leaf: {value: <number>, unit: <text, optional>, source: <citation | "estimate: why
# (range)">}.  REFERENCE = docs/reference.md; LIPE_YAML = mechanics/devices/lipe.yaml (the
# treadmill rig's file: the same exoskeleton).

exoskeleton:
  pelvis_kg: {value: 3.58, unit: kg, source: "LIPE_YAML exoskeleton.pelvis_kg (estimate: 13 kg total minus actuators and legs)"}
  hip_actuator_kg: {value: 1.81, unit: kg, source: "REFERENCE LIPE: actuator mass 1.81 kg (each, at the hip axis, carried by the pelvis frame)"}
  thigh_kg: {value: 1.2, unit: kg, source: "LIPE_YAML exoskeleton.thigh_kg (estimate)"}
  shank_kg: {value: 1.1, unit: kg, source: "LIPE_YAML exoskeleton.shank_kg (estimate: four-bar knee, gas spring, wire linkage, cuff)"}
  foot_kg: {value: 0.6, unit: kg, source: "LIPE_YAML exoskeleton.foot_kg (estimate); it stands on the floor with the wearer's foot: both weigh on the sole (foot_fn) at Winter's foot COM (mechanics/lipe_sit_stand.py)"}
  thigh_com_fraction: {value: 0.40, source: "LIPE_YAML (estimate)"}
  shank_com_fraction: {value: 0.35, source: "LIPE_YAML (estimate)"}
  pelvis_com_height_m: {value: 0.15, unit: m, source: "LIPE_YAML (estimate)"}

gas_spring:
  extended_length_m: {value: 0.310, unit: m, source: "REFERENCE LIPE: Shuangshan 310-100N, read as 310 mm extended eye-to-eye length (the length-force naming of catalogue gas springs; estimate of the reading)"}
  nominal_force_N: {value: 100.0, unit: N, source: "REFERENCE LIPE: 310-100N, read as F1 = 100 N at the extended end (estimate of the reading)"}
  stroke_m: {value: 0.110, unit: m, source: "estimate: 310 mm catalogue gas springs have 100-120 mm strokes; must exceed the 95.5 mm the knee's 120 deg needs (mechanics/gas_spring.py)"}
  k_factor: {value: 1.3, source: "estimate: F2 / F1 of standard gas springs 1.2-1.4 (springinchina.com; industrialgassprings.com 'K factor')"}
  polytropic_n: {value: 1.0, source: "estimate: isothermal for a seconds-long posture transfer (Boyle's law, gastac.com); 1.0-1.4"}
  friction_N: {value: 20.0, unit: N, source: "estimate: dynamic friction F3 - F1 (avmind.com 'Friction'), 10-30 N for a 100 N spring"}
  friction_speed_mps: {value: 0.005, unit: m/s, source: "estimate: tanh regularisation of the friction, 1-10 mm/s"}
  start_play_m: {value: 0.003, unit: m, source: "estimate: rod / seal end play over which the force builds from 0 to F1 (the breakaway, avmind.com), 1-5 mm"}
  cushion_m: {value: 0.010, unit: m, source: "estimate: oil cushion at the end of the compression (hahn-gasfedern.com: oil cushions the end positions), 5-15 mm"}
  cushion_stiffness_N_per_m2: {value: 2.0e+7, unit: N/m^2, source: "estimate: 2 kN at the bottom of the 10 mm cushion (quadratic), 0.5e7-1e8"}
  end_damping_Ns_per_m: {value: 300.0, unit: N s/m, source: "estimate: extension end damping through the oil (avmind.com dimension H), 100-1000 N s/m"}
  end_damping_zone_m: {value: 0.010, unit: m, source: "estimate: the last 10 mm of the extension, 5-20 mm"}
  hinge_radius_m: {value: 0.07, unit: m, source: "estimate: thigh hinge 70 mm from the knee axis (50-90 mm); with it the free travel over the knee's 0..120 deg (99 mm) fits the 105 mm guide"}
  engage_deg: {value: 10.0, unit: deg, source: "estimate: the limiter holds the lower end where the spring is just extended at 10 deg knee flexion (5-15 deg): no force near the straight knee"}
  guide_length_m: {value: 0.105, unit: m, source: "REFERENCE LIPE: 105 mm linear guide on the shank"}
  limiter_closed: {value: 1.0, source: "REFERENCE LIPE: the position limiter is closed for posture transfer (1 = closed, 0 = open: walking)"}

joints:
  hip_min_deg: {value: -20.0, unit: deg, source: "REFERENCE LIPE: hip extension ~20 deg"}
  hip_max_deg: {value: 120.0, unit: deg, source: "REFERENCE LIPE: hip flexion ~120 deg"}
  knee_min_deg: {value: 0.0, unit: deg, source: "REFERENCE LIPE: knee 0..120 deg"}
  knee_max_deg: {value: 120.0, unit: deg, source: "REFERENCE LIPE: knee 0..120 deg"}
  knee_damping_Nms_per_rad: {value: 1.0, unit: N m s/rad, source: "LIPE_YAML knee.free_damping_Nms_per_rad (estimate: joint friction)"}
  ankle_min_deg: {value: -30.0, unit: deg, source: "REFERENCE LIPE: ankle plantar ~30 deg"}
  ankle_max_deg: {value: 15.0, unit: deg, source: "REFERENCE LIPE: ankle dorsal ~15 deg"}
  ankle_stiffness_Nm_per_rad: {value: 20.0, unit: N m/rad, source: "LIPE_YAML ankle.stiffness_Nm_per_rad (estimate: spiral springs, neutral 0)"}
  ankle_damping_Nms_per_rad: {value: 0.5, unit: N m s/rad, source: "LIPE_YAML (estimate)"}
  stop_stiffness_Nm_per_rad: {value: 1.0e+4, unit: N m/rad, source: "LIPE_YAML knee.stop_stiffness_Nm_per_rad (estimate: stiff end stop)"}
  stop_damping_Nms_per_rad: {value: 30.0, unit: N m s/rad, source: "LIPE_YAML (estimate)"}

posture:
  knee_sit_deg: {value: 100.0, unit: deg, source: "estimate: seated with the feet slightly behind the knees, thighs horizontal (90-110 deg); within LIPE's 0..120"}
  ankle_sit_deg: {value: 10.0, unit: deg, source: "estimate: shanks tilted 10 deg forward seated (0-15, LIPE dorsal stop 15 deg)"}
  ankle_stand_deg: {value: 3.0, unit: deg, source: "estimate: standing, the body leans 3 deg forward onto the crutches (0-6; CUHK-EXO model 4 deg, mechanics/devices/cuhk_exo.yaml)"}

seat:
  depth_m: {value: 0.08, unit: m, source: "estimate: thigh axis above the seat (half thigh thickness, soft tissue, the exo's cuff), 0.06-0.10 m"}
  stiffness_N_per_m: {value: 5.0e+4, unit: N/m, source: "estimate: padded chair and soft tissue, 2e4-2e5 N/m per contact point"}
  damping_Ns_per_m: {value: 2.0e+3, unit: N s/m, source: "DESIGN known pitfalls: d ~ 2e3 N s/m with ObjectContactSphereSphere"}
  friction_coefficient: {value: 0.5, source: "estimate: clothing on a chair, 0.3-0.7"}
  friction_zone_mps: {value: 0.02, unit: m/s, source: "LIPE_YAML contact.friction_zone_mps (estimate)"}
  sphere_radius_m: {value: 0.02, unit: m, source: "estimate: rounding of the buttock / thigh contact, 0.01-0.05 m"}
  surface_radius_m: {value: 100.0, unit: m, source: "modelling: the flat seat as a large sphere (mechanics/contact.py), 0.3 mm sag at 0.25 m"}

crutches:
  tip_ahead_m: {value: 0.35, unit: m, source: "estimate: crutch tips 0.35 m ahead of the ankles (CUHK-EXO model, mechanics/devices/cuhk_exo.yaml), 0.25-0.5 m"}
  stiffness_N_per_m: {value: 2.0e+4, unit: N/m, source: "estimate: arm + crutch compliance per crutch (CUHK-EXO hand spring 2e4 N/m, mechanics/devices/cuhk_exo.yaml), 1e4-5e4"}
  damping_Ns_per_m: {value: 1.5e+3, unit: N s/m, source: "estimate: damping ratio ~0.6 of the ~80 kg body on both arms (2 x 2e4 N/m), 1e3-3e3"}
  share_seated: {value: 0.1, source: "estimate: the arms rest on the crutches seated, 0-0.2 of the body weight on both"}
  share_transfer: {value: 0.6, source: "estimate: the paraplegic wearer's planned push on both crutches while the knees move (stage 2), 0.5-0.9 of the body weight: below it the shoulders sag, the near-straight knee buckles (docs/lipe_sit_stand.md)"}
  share_standing: {value: 0.2, source: "estimate: standing on feet and crutches, 0.2-0.4 of the body weight on both crutches"}
  pitch_stiffness_Nm_per_rad: {value: 600.0, unit: N m/rad, source: "estimate: the shoulder muscles holding the trunk's pitch against each crutch (CUHK-EXO shoulder spring 600 N m/rad, mechanics/devices/cuhk_exo.yaml), 200-1500"}
  pitch_damping_Nms_per_rad: {value: 60.0, unit: N m s/rad, source: "estimate: CUHK-EXO shoulder damping 60 N m s/rad (mechanics/devices/cuhk_exo.yaml), 20-150"}
  push_up_m: {value: 0.008, unit: m, source: "estimate: the push-up at the end of the rise, the shoulders aimed this far above the straight-leg height until the knees are straight (0.005-0.03 m; docs/lipe_sit_stand.md)"}

solver:
  spectral_radius: {value: 0.8, source: "LIPE_YAML solver (measured there)"}
  newton_relative_tolerance: {value: 1.0e-5, source: "LIPE_YAML solver (measured there)"}
  jacobian_update_iterations: {value: 3, source: "LIPE_YAML solver (measured there)"}
  settle_time_s: {value: 0.5, unit: s, source: "estimate: the seated posture settles on the seat"}
