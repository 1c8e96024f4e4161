"""LIPE posture transfer end to end (issue 20): scenarios/lipe_sit_stand.yaml, the whole run
(14 s simulated, ~12 s wall): sit-to-stand and stand-to-sit with the posture_transfer FMU, the
hip drives' electrical chain, CAN; every check passes, none as a WARN, and the figures of
docs/lipe_sit_stand.md hold
(bench/lipe_sit_stand.py computes them)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.master import run_scenario
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario

SCENARIO = PROJECT_ROOT / "scenarios" / "lipe_sit_stand.yaml"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("sit_stand") / "lipe_sit_stand.mcap"
    result = run_scenario(load_scenario(SCENARIO), out, progress=False)
    return result, out


def test_every_check_passes(run):
    result, _ = run
    assert result.status == "completed", result.error
    missed = [v.message for v in result.verdicts if not v.passed]
    assert not missed, missed
    assert all(v.severity == "fail" for v in result.verdicts)  # no check is a WARN
    names = {v.name for v in result.verdicts}
    assert {
        "gear_within_rated",
        "hip_torque_lipe_nominal",
        "knee_straight_standing",
        "seated_again_knee",
        "gas_spring_within_stroke",
        "feet_stay_loaded",
        "feet_do_not_slide",
    } <= names


def test_the_figures_of_the_record(run, bench_script):
    f = bench_script("lipe_sit_stand").figures(run[1])
    up, down = f["sit-to-stand"], f["stand-to-sit"]
    # measured 13.3 / 12.1 N m: the crutches carry the body, the hips its trunk (record)
    assert 5.0 < up["peak_hip_torque_Nm"] < 52.0 and 5.0 < down["peak_hip_torque_Nm"] < 52.0
    assert up["gear_zone_max"] == 0 and down["gear_zone_max"] == 0
    g = f["gas_spring"]
    assert 110.0 < g["peak_force_N"] < 140.0  # measured 127.8 N (F1 100 N, friction, gas law)
    assert 7.0 < g["peak_torque_Nm"] < 11.0  # measured 8.9 N m near 100 deg
    assert 60.0 < g["max_compression_mm"] < 80.0  # measured 72.8 mm of the 110 mm stroke
    lo, hi = f["knee_deg"]
    assert lo < 5.0 and 95.0 < hi < 110.0  # measured 1.1 .. 101.3 deg
    assert f["foot_fn_min_N"] > 0.0 and 0.5 < f["crutches_peak_share"] < 1.0
    # the floor under each sole: measured 43.9 N least (the foot's 15.8 N weight in), ft / fn
    # 0.59 at the 100 Hz record (0.63 at full rate, the check), against mu 0.8
    assert f["foot_fn_min_N"] > 25.0 and f["foot_friction_ratio_max"] < 0.8
    lo, hi = f["foot_cop_mm"]
    assert lo > -67.0 and hi < 200.0  # inside the sole (Winter: heel -67, toe tip +200 mm)


def test_the_hips_intervene_early_and_exit_late(run):
    """Sit-to-stand: in stage 1 (1-2 s) the hip extends while the knee stays seated; in
    stage 3 (5-6 s) the hip still extends by ~20 deg while the knee, which ends stage 2 late
    (measured 14.9 deg at 5 s; the plan's 0), finishes straightening (4.4 deg at 6 s)."""
    rec = read_run(run[1])
    j = rec.topics["joints"]
    t = j.t_s
    hip, knee = np.degrees(j.column("q_hip_l")), np.degrees(j.column("q_knee_l"))

    def span(a, b, x):
        sel = (t >= a) & (t < b)
        return float(x[sel].max() - x[sel].min())

    assert span(1.0, 2.0, hip) > 8.0 and span(1.0, 2.0, knee) < 2.0
    in3 = (t >= 5.0) & (t < 6.0)
    assert span(5.0, 6.0, hip) > 15.0
    assert float(knee[in3].max()) < 20.0 and float(knee[in3][-1]) < 6.0
    c = rec.topics["controller"]
    stages = set(np.unique(c.column("stage")).astype(int))
    assert stages == {0, 1, 2, 3}
    assert math.isclose(float(c.column("standing")[-1]), 0.0)
