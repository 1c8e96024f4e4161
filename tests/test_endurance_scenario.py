"""The shipped 4.5 h endurance scenario in its accelerated mode, as CI runs it.

Full-fidelity gait cycles between cycle-averaged jumps of the slow states
(cosim/endurance.py); the comparison with a full-fidelity run is bench/endurance_accuracy.py.
Here: the run lasts its 4.5 h (the rig's gait of cadence 59.1 draws ~53 W; the cadence-61 gait
reached the cutoff at 3.70 h: docs/decisions.md, "The 4.5 h endurance"), its checks are
evaluated, and its energy bookkeeping is consistent with the battery's own state and with the
jump log.  The cutoff inside a jump is tests/cosim/test_endurance.py's.
"""

import pytest

from cosim.cli import main
from cosim.master import run_scenario
from cosim.results import read_run
from cosim.scenario import PROJECT_ROOT, load_scenario
from electrical.system import LIPE_ELECTRICAL_YAML, SINKS, ElectricalParams

ENDURANCE = PROJECT_ROOT / "scenarios" / "lipe_endurance_4h30.yaml"


@pytest.fixture(scope="module")
def endurance(tmp_path_factory):
    sc = load_scenario(ENDURANCE)
    assert sc.endurance.mode == "cycle_averaged" and sc.duration_s == 16200.0
    out = tmp_path_factory.mktemp("endurance") / "endurance.mcap"
    result = run_scenario(sc, out, progress=False)
    return sc, result, read_run(out)


def test_runs_its_4h30_with_checks_and_a_jump_log(endurance):
    sc, result, run = endurance
    assert result.status == "completed" and result.t_end_s == pytest.approx(sc.duration_s)
    v = {x.name: x for x in result.verdicts}
    assert v["battery_lasts_4h30"].passed
    assert v["winding_temperature"].passed
    # a warning: the knee-relock impacts on the load side (docs/decisions.md)
    assert v["hip_torque_repeated_peak"].severity == "warn"
    jumps = [d for _, d in run.json["/endurance"]]
    summary = run.last_json("/summary")
    assert summary["jumped_s"] == pytest.approx(sum(d["dt_s"] for d in jumps), abs=1e-6)
    assert summary["jumped_s"] > 0.95 * result.t_end_s  # full fidelity < 5 % of the time
    assert jumps[-1]["reason"] == "end"
    e = run.topics["endurance"]
    slow = e.column("slow_sample") > 0.5
    assert slow.sum() == len(jumps)  # one marked sample at the end of every jump
    assert not [d for _, d in run.json.get("/events", []) if d["kind"] == "battery_cutoff"]


def test_energy_is_consistent_with_the_battery_state(endurance):
    """Chemical energy taken = the sinks (to round-off, jumps included) and = the OCV energy
    between the start and end SOC of the pack model (trapezoid-corrected jumps)."""
    _, _, run = endurance
    b = run.topics["battery"]
    e_batt = b.column("e_batt_J")[-1]
    assert sum(b.column(f"e_{k}_J")[-1] for k in SINKS) == pytest.approx(e_batt, rel=1e-9)
    p = ElectricalParams.from_yaml(LIPE_ELECTRICAL_YAML).battery
    soc_end = b.column("soc")[-1]
    e_ocv = p.ocv_energy_J(1.0) - p.ocv_energy_J(soc_end)
    assert e_batt == pytest.approx(e_ocv, rel=0.01)  # OCV(T) and charge phases aside
    assert 0.05 < soc_end < 0.25  # 0.14 measured: the pack outlasts the 4.5 h


def test_inspect_reports_the_jumps(endurance, capsys):
    _, result, run = endurance
    assert main(["inspect", str(result.path)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert f"accelerated endurance: {len(run.json['/endurance'])} jumps over" in out


def test_report_of_the_endurance_run_is_small_and_quick(endurance, tmp_path):
    """exocosim report on the shipped accelerated endurance run (the issue: < 20 MB, < 30 s;
    measured ~5 MB in ~2 s, bench/report_endurance.py)."""
    import time

    from cosim.report import write_report

    _, _, run = endurance
    t0 = time.perf_counter()
    rep = write_report([run], tmp_path / "endurance.html")
    wall = time.perf_counter() - t0
    assert rep.path.stat().st_size == rep.bytes < 20e6 and wall < 30.0
    assert {"torque-hip_l", "soc", "temp-winding", "energy", "cycle-stride-time-s"} <= set(
        rep.plots
    )
