# CUHK-EXO (docs/reference.md, CUHK-EXO): a 66 kg, 1.70 m paraplegic wearer walks overground on two
# forearm crutches, 11 single steps of 6 s (SLSP ~2.9 s, DLSP ~3.1 s: the odom reference's
# stage timing, docs/reference.md), with the odom controller (published crutch-gait reference + ODOM hip
# modification from the system COP at 50 Hz + joint PD at 1 kHz).  The patient's arms are part
# of the mechanics (mechanics/patient_arms.py: the COM crutch law of bench/cuhk_exo_walk.py)
# and follow the controller's metronome (same step period, walking from t = 0 as the
# controller's mode 1).  Other wearers with the same file: bench/cuhk_exo_cosim.py --wearer-kg
# or `wearer:` edited (the odom mass parameters p, r, q follow the wearer).  Results and what
# is short (the step: ~0.10-0.14 m of progress per step, REFERENCE ~0.27 m): docs/decisions.md,
# "CUHK-EXO preset", and docs/cuhk_exo.md (issue 21).
name: cuhk_exo_walk
description: >
  CUHK-EXO with a 66 kg, 1.70 m paraplegic wearer on two crutches: 66 s of overground crutch
  walking (10+ single steps of 6 s), odom controller, patient-arm COM law in the mechanics,
  4 drives on one CAN FD bus.
device: cuhk_exo
wearer: {mass_kg: 66, height_m: 1.70}
controller:
  fmu: odom
  mode: 1          # walk from t = 0 (the patient's gait clock starts with it)
  parameters: {}   # the FMU's defaults: 6 s per step, PD 600/40 hip, 400/25 knee, 100 N*m;
                   # mass parameters p, r, q: from the wearer (cosim/devices.py cuhk_exo)
gait: {ramp_s: 3.0}  # odom's start ramp (the reference blended in over 3 s)
duration_s: 66.0
step_s: 0.001
recording: {rate_hz: 100}
# 4 drives at 1 kHz overload one classic 1 Mbit/s bus (docs/design.md): one CAN FD bus, 1 Mbit/s
# arbitration / 5 Mbit/s data (as AutoLEE-II; tests/cosim/test_master_four_drives.py)
can:
  sample_offset_s: 0.0005
  buses:
    - {name: can0, drives: [1, 2, 3, 4], bitrate_bps: 1000000, data_bitrate_bps: 5000000}
checks:
  - {name: did_not_fall, signal: contact.cog_y, reduce: min, min: 0.80}
  # >= 10 steps: the front ankle starts at ~0.08 m and must pass 1.0 m (>= 0.09 m a step)
  - {name: walked_10_steps, signal: contact.front_foot_x, reduce: final, min: 1.0}
  - {name: crutch_swings, signal: contact.crutch_swings, reduce: final, min: 20.0}
  # peak crutch tip force: at most 0.5 of the weight of the heaviest preset system (100 kg
  # wearer + 25 kg, 613 N); an arm-load limit of this check (estimate), not a crutch rating
  - {name: crutch_force_peak, signal: contact.crutch_fn, reduce: max, max: 613.0}
  # joint torques within the drives: the reducer's 120 N*m repeated peak (hd_size20_160.yaml)
  # time the COP spends outside odom's published desired areas (30-42 % of stance foot -> tips in
  # SLSP, of front foot -> tips in DLSP: docs/reference.md "defined the same way") at its 50 Hz
  # updates, after the 3 s ramp: below half of the time (issue 21); measured 0.223 (50 kg 0.201,
  # 100 kg 0.417: bench/cuhk_exo_cosim.py --wearer-kg)
  - {name: cop_time_outside, signal: controller.cop_outside, reduce: mean, max: 0.5, after_s: 3.0}
  - {name: joint_torque_peak, signal: joints.tau_joint, reduce: max_abs, max: 120.0}
  - {name: winding_temperature, signal: motors.t_winding_degC, reduce: max, max: 125.0}
  - {name: battery_never_cut_off, signal: battery.cutoff, reduce: max, max: 0.5}
  - {name: bus_load, signal: bus.load, reduce: max, max: 0.8}
