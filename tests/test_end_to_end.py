"""End-to-end: scenario YAML -> co-simulation (Exudyn + electrical + FMU + CAN) -> MCAP -> checks.

One short LIPE treadmill run (shared by the tests of this module) asserting on physical
results: the SOC falls by the integrated battery current, the hip torque is non-zero and
periodic at the stride period, every CAN frame is delivered in time.
"""

from pathlib import Path

import numpy as np
import pytest

from cosim.cli import main
from cosim.master import Master, run_scenario
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario, parse_scenario
from cosim.summary import energy_breakdown
from electrical.system import SINKS

QUICK = PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml"
DURATION_S = 8.0  # ramp 3 s + 3 strides of 1.5 s at full speed


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    sc = load_scenario(QUICK).model_copy(update={"duration_s": DURATION_S})
    out = tmp_path_factory.mktemp("e2e") / "quick.mcap"
    result = run_scenario(sc, out, progress=False)
    return sc, result, read_run(out)


def test_run_completes_and_records_everything(quick_run):
    sc, result, run = quick_run
    assert result.status == "completed" and result.steps == round(DURATION_S / sc.step_s)
    assert [v.name for v in result.verdicts] == [c.name for c in sc.checks]
    assert [d["name"] for _, d in run.json["/checks"]] == [c.name for c in sc.checks]
    assert run.complete and run.metadata["scenario"]["text"] == sc.source_text
    assert run.metadata["fmu"]["sha256"]
    assert abs(run.duration_s - DURATION_S) < 1e-9
    n_rec = round(DURATION_S * sc.recording.rate_hz) + 1  # samples at t = 0 and every 10 ms
    for topic in ("joints", "motors", "battery", "contact", "controller", "bus"):
        assert run.message_count[f"/{topic}"] == n_rec


def test_soc_falls_by_integrated_current(quick_run):
    sc, _, run = quick_run
    b = run.topics["battery"]
    t, i, soc = b.t_s, b.column("i_batt"), b.column("soc")
    capacity_c = 10.0 * 3600.0  # 10 Ah pack (docs/reference.md, battery)
    assert i.mean() > 0.2  # electronics baseline alone draws more than 0.2 A at 24 V
    charge = np.trapezoid(i, t)  # recorded at 100 Hz: trapezoid error << 1 %
    dsoc = soc[0] - soc[-1]
    assert dsoc > 0
    assert dsoc == pytest.approx(charge / capacity_c, rel=0.02)


def test_hip_torque_nonzero_and_periodic(quick_run):
    sc, _, run = quick_run
    # the drive's torque (the load side adds the knee-relock impacts, docs/decisions.md)
    j = run.topics["motors"]
    t = j.t_s
    tau = j.column("tau_drive_hip_l")
    steady = t >= sc.gait.ramp_s + 0.5
    x = tau[steady] - tau[steady].mean()
    assert np.sqrt(np.mean(x**2)) > 2.0  # N*m: the hip does real work
    period = 120.0 / sc.gait.cadence_spm
    lag = round(period * sc.recording.rate_hz)
    a, b = x[:-lag], x[lag:]
    corr = float(np.dot(a, b) / np.sqrt(np.dot(a, a) * np.dot(b, b)))
    assert corr > 0.8, corr  # one stride later the torque repeats
    # The two hips are half a stride apart.
    tau_r = j.column("tau_drive_hip_r")[steady]
    half = lag // 2
    assert np.corrcoef(x[:-half], (tau_r - tau_r.mean())[half:])[0, 1] > 0.7


def test_can_frames_delivered(quick_run):
    sc, result, run = quick_run
    bus = run.topics["bus"]
    frames = bus.column("frames")
    # Per recorded 10 ms interval: 10 steps x (SYNC + 2 feedback + 2 commands).
    assert np.all(frames[1:] == 10 * 5)
    assert np.all(bus.column("late_commands") == 0) and np.all(bus.column("timeouts") == 0)
    load = bus.column("load")[1:]
    assert 0.4 < load.mean() < 0.7  # docs/design.md: ~50-60 % for this traffic at 1 Mbit/s
    # The controller saw the mechanics through the DBC quantisation (0.0001 rad).
    c, jn = run.topics["controller"], run.topics["joints"]
    err = np.abs(c.column("in_q_hip_l")[1:] - jn.column("q_hip_l")[:-1])
    qd_max = np.abs(jn.column("qd_hip_l")).max()  # one sample of motion plus half an LSB
    assert err.max() < 0.0001 * 0.5 + qd_max / sc.recording.rate_hz


def test_belt_carries_the_rig(quick_run):
    sc, _, run = quick_run
    c = run.topics["contact"]
    steady = c.t_s >= sc.gait.ramp_s
    fn = c.column("foot_fn_l")[steady] + c.column("foot_fn_r")[steady]
    fixture = c.column("fixture_force")[steady]
    total_weight = 83.0 * 9.81  # 70 kg dummy + 13 kg LIPE (mechanics/devices/lipe.yaml)
    assert fn.mean() > 100.0  # N: the belt carries the weight the fixture does not
    # Vertical balance on average over whole strides: belt + fixture = weight (the pelvis
    # ends where it started within a few mm, so its momentum change is negligible).
    assert (fn + fixture).mean() == pytest.approx(total_weight, rel=0.03)


def test_feet_alternate_stance_and_swing(quick_run):
    sc, _, run = quick_run
    c = run.topics["contact"]
    steady = c.t_s >= sc.gait.ramp_s
    for side in ("l", "r"):
        f = c.column(f"foot_fn_{side}")[steady]
        # measured 0.70 / 0.25: the swing foot brushes the belt early in its swing (the rig
        # keeps the footboards near the belt; docs/decisions.md, "What walks means")
        assert (f > 20.0).mean() > 0.3 and (f < 1.0).mean() > 0.2


def test_impossible_limit_makes_run_exit_nonzero(tmp_path: Path):
    text = QUICK.read_text().replace("min: 0.98", "min: 1.01")  # SOC cannot end above 100 %
    f = tmp_path / "impossible.yaml"
    f.write_text(text)
    out = tmp_path / "impossible.mcap"
    code = main(
        [
            "run",
            str(f),
            "-q",
            "--duration",
            "0.2",
            "-o",
            str(out),
            "--junit",
            str(tmp_path / "j.xml"),
        ]
    )
    assert code == 1
    assert 'failures="1"' in (tmp_path / "j.xml").read_text()
    assert main(["check", str(out)]) == 1
    assert main(["inspect", str(out)]) == 0


def test_validate_and_bad_fmu(tmp_path: Path, capsys):
    assert main(["validate", str(QUICK)]) == 0
    f = tmp_path / "s.yaml"
    f.write_text(QUICK.read_text().replace("fmu: pd_trajectory", "fmu: nothere.fmu"))
    assert main(["validate", str(f)]) == 2
    assert "nothere.fmu not found" in capsys.readouterr().err.replace("\n", "")


def test_an_output_that_is_a_folder_is_refused_before_the_run(tmp_path: Path, capsys):
    quick = str(PROJECT_ROOT / "scenarios" / "lipe_treadmill_quick.yaml")
    assert main(["run", quick, "-q", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"-o {tmp_path}: is a folder" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_deterministic(tmp_path: Path):
    sc = parse_scenario(QUICK.read_text(), QUICK).model_copy(update={"duration_s": 0.5})
    a = run_scenario(sc, tmp_path / "a.mcap", progress=False)
    b = run_scenario(sc, tmp_path / "b.mcap", progress=False)
    ra, rb = read_run(a.path), read_run(b.path)
    for topic in ra.topics:
        np.testing.assert_array_equal(ra.topics[topic].values, rb.topics[topic].values)


def test_unknown_controller_parameter_names_file_and_key(tmp_path: Path, capsys):
    f = tmp_path / "s.yaml"
    f.write_text(QUICK.read_text().replace("kp: 400.0", "kpp: 400.0"))
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert str(f) in err and "controller" in err and "unknown parameter 'kpp'" in err


def test_compliant_gear_run_walks_and_balances(tmp_path):
    """electrical.gear_compliance: the rotor inertia moves from the thigh (mechanics) to the
    electrical side; the rig still walks and the energy balance still closes."""
    sc = load_scenario(QUICK)
    sc = sc.model_copy(
        update={
            "duration_s": 6.0,
            "electrical": sc.electrical.model_copy(update={"gear_compliance": True}),
        }
    )
    out = tmp_path / "compliant.mcap"
    m = Master(sc, out)
    assert m.mech.params.reflected_inertia_kgm2 == 0.0
    assert m.elec.compliance[0].j == pytest.approx((3.06e-4 + 1.93e-5) * 160**2)
    result = m.run(progress=False)
    assert result.status == "completed"
    run = read_run(out)
    c = run.topics["contact"]
    late = c.t_s > sc.gait.ramp_s
    for side in ("l", "r"):
        fn = c.column(f"foot_fn_{side}")[late]
        assert (fn < 1.0).mean() > 0.1 and (fn > 50.0).mean() > 0.3  # steps: lift and load
    b = run.topics["battery"]
    total = sum(b.column(f"e_{k}_J")[-1] for k in SINKS)
    assert total == pytest.approx(b.column("e_batt_J")[-1], rel=1e-9)


def test_inspect_shows_where_the_energy_went(quick_run, capsys):
    _, result, run = quick_run
    rows = energy_breakdown(run)
    assert [r[0] for r in rows] == list(SINKS)
    b = run.topics["battery"]
    assert sum(e for _, e, _ in rows) == pytest.approx(b.column("e_batt_J")[-1], rel=1e-9)
    assert main(["inspect", str(result.path)]) == 0
    out = capsys.readouterr().out
    assert "where the battery energy went" in out and "loss_gear" in out


def test_fmi3_build_of_the_controller_gives_the_same_run(tmp_path):
    """controller.fmu: pd_trajectory_fmi3 swaps in the FMI 3.0 build of the same controller;
    the whole co-simulation is bit-identical to the FMI 2.0 run."""
    base = load_scenario(QUICK).model_copy(update={"duration_s": 2.0})
    cols = {}
    for fmu in ("pd_trajectory", "pd_trajectory_fmi3"):
        ctrl = base.controller.model_copy(update={"fmu": fmu})
        sc = base.model_copy(update={"controller": ctrl})
        out = tmp_path / f"{fmu}.mcap"
        assert run_scenario(sc, out, progress=False).status == "completed"
        run = read_run(out)
        cols[fmu] = (run.topics["joints"].values, run.metadata["fmu"]["fmiVersion"])
    assert cols["pd_trajectory_fmi3"][1] == "3.0" and cols["pd_trajectory"][1] == "2.0"
    assert np.array_equal(cols["pd_trajectory"][0], cols["pd_trajectory_fmi3"][0])


def test_gait_cycle_metrics_are_recorded(quick_run):
    sc, _, run = quick_run
    cycles = [d for _, d in run.json["/cycles"]]
    stride = 120.0 / sc.gait.cadence_spm
    assert len(cycles) >= 2
    for c in cycles[1:]:  # after the ramp: full-speed strides
        assert c["stride_time_s"] == pytest.approx(stride, abs=2e-3)
        assert c["step_length_m"] == pytest.approx(sc.gait.speed_mps * stride / 2, rel=1e-3)
        assert 0.0 < c["energy_per_m_J"] < 1000.0
        assert set(c["peak_tau_Nm"]) == {"hip_l", "hip_r"}
        # load side: the knee-relock impacts, ~250 N m (docs/decisions.md), bounded
        assert 0.0 < max(c["peak_tau_Nm"].values()) < 500.0
        assert 0.0 < min(c["rmse_rad"].values())
        # measured 0.31-0.32 m along a 0.25 m foot (heel to toe-tip roll plus slip on the belt)
        assert all(0.15 < x < 0.4 for x in c["cop_excursion_m"].values())


def test_the_motor_stays_inside_its_envelope_at_the_cutoff_voltage(quick_run, bench_script):
    # issue 20: |R i + k omega| <= m (23.1 V - the run's sag), |i| <= the peak current, every
    # sample from the start (bench/lipe_motor_envelope.py; margin ~0.3 V in the 60 s walk)
    _, _, run = quick_run
    e = bench_script("lipe_motor_envelope").envelope(run)
    for name, j in e["joints"].items():
        assert j["outside_share"] == 0.0, (name, j)
        assert j["worst_voltage_margin_V"] > 0.0


def test_a_check_names_a_port_not_a_prefix(quick_run):
    # contact.knee_locked is the latch state (0 / 1) of both knees, not also the
    # knee_locked_angle port that shares its prefix: online and when read back
    sc, result, run = quick_run
    v = next(v for v in result.verdicts if v.name == "walk_knees_lock_in_stance")
    c = run.topics["contact"]
    assert c.select("knee_locked") == ["knee_locked_l", "knee_locked_r"]
    shares = [float(c.column(f).mean()) for f in c.select("knee_locked")]
    assert v.value == pytest.approx(min(shares), abs=0.02)  # 100 Hz record vs every step
    assert 0.3 < v.value < 0.8


def test_the_hip_work_split_matches_the_online_cycle_power(quick_run, bench_script):
    # bench/energy_table.py: single stance, double stance and swing partition the recorded
    # samples (100 Hz), so their parts add up to the mean of tau * qd over every sample; that
    # equals the cycles' mean power (cosim/cycle_metrics.py, every 1 ms step) over the same
    # cycles to the sampling's error (a cycle's power peaks at 85 W)
    _, _, run = quick_run
    bench = bench_script("energy_table")
    cycles = [c for _, c in run.json["/cycles"] if c["t_start_s"] >= 2.0]
    assert len(cycles) >= 2
    t0, t1 = cycles[0]["t_start_s"], cycles[-1]["t_end_s"]
    power, double = bench.hip_power(run, t0, t1)
    assert 0.2 < double < 0.5  # the rear foot rides the belt before the front one lands
    j = run.topics["joints"]
    sel = (j.t_s >= t0) & (j.t_s <= t1)
    for s, parts in power.items():
        net = sum(pos + neg for pos, neg in parts.values())
        every = float(np.mean((j.column(f"tau_joint_hip_{s}") * j.column(f"qd_hip_{s}"))[sel]))
        assert net == pytest.approx(every, rel=1e-9, abs=1e-12), (s, net, every)
        # the belt turns the locked stance leg, the hip holds it back; the swing is driven
        assert sum(parts["single"]) < 0.0 < sum(parts["swing"]), (s, parts)
        online = sum(c["mean_power_W"][f"hip_{s}"] * c["stride_time_s"] for c in cycles)
        online /= sum(c["stride_time_s"] for c in cycles)
        # measured: 0.83 / 1.00 W sampled against 0.95 / 0.99 W online
        assert net == pytest.approx(online, abs=0.2), (s, net, online)
