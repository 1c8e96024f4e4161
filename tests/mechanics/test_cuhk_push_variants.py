"""bench/cuhk_exo_push_variants.py: the ``--joints`` / ``--wearer-kg`` overrides reach the
model's parameters, and ``--trace`` prints the recorded samples (docs/cuhk_exo.md, "Step
length": the push-off spring runs)."""

import math
from pathlib import Path

import numpy as np

import mechanics.cuhk_exo as ce
from cosim.results import read_run


def test_overrides_and_trace(tmp_path, monkeypatch, bench_script):
    # _run replaces CuhkExoParams.from_yaml (it runs in a worker process): restore it after
    monkeypatch.setattr(ce.CuhkExoParams, "from_yaml", ce.CuhkExoParams.from_yaml)
    b = bench_script("cuhk_exo_push_variants")
    joints = {"ankle_stiffness_Nm_per_rad": 300.0, "ankle_neutral_deg": 4.0}
    job = ("cuhk_exo_walk", {"tip_ahead_m": 0.25}, {"odom_enable": 0.0}, joints, 50.0, 0.3,
           (0.1, 0.3, 0.1), str(tmp_path))  # fmt: skip
    row = b._run(job)
    assert row["status"] == "completed" and row["wearer_kg"] == 50.0
    p = ce.CuhkExoParams.from_yaml(wearer_mass_kg=50.0)  # the replaced reader, as the run saw it
    assert p.joints.ankle_stiffness_Nm_per_rad == 300.0 and p.joints.ankle_neutral_deg == 4.0
    assert p.arms.tip_ahead_m == 0.25
    lines = row["trace"]
    assert lines[0] == b.TRACE_HEAD and len(lines) == 4  # 0.1, 0.2, 0.3 s
    r = read_run(Path(tmp_path) / "cuhk_exo_walk.mcap")
    c, j = r.topics["contact"], r.topics["joints"]
    i = int(np.searchsorted(c.t_s, 0.2 - 1e-9))
    cols = lines[2].split()
    assert float(cols[0]) == round(float(c.t_s[i]), 2)
    assert float(cols[1]) == round(float(c.column("sole_fn_heel_l")[i]))
    assert float(cols[8]) == round(float(c.column("foot_x_l")[i]), 3)
    k = int(np.searchsorted(j.t_s, 0.2 - 1e-9))
    assert float(cols[18]) == round(math.degrees(float(j.column("q_ankle_l")[k])), 1)
    # odom's support code: the left leg swings from u = 0.01 (0.12 s): right stance, 2
    assert cols[-1] == "2"
    assert row["cop_outside"] is None  # no sample after the 3 s ramp
