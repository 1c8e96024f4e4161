"""The odom FMU (fmus/odom/): FMI 2 and FMI 3 builds validate, meet the contract, read back
their start values, equal the Python reference controller/odom.py bit for bit, and run in
fmpy's own master."""

from __future__ import annotations

import math
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from controller.contract import check_controller
from controller.odom import DLSP, Odom, OdomParams
from controller.shipped import shipped_fmu

H = 1e-3
VR_IN = list(range(16))  # q[4], qd[4], tau_meas[4], foot_x[2], crutch_x, cop_x
VR_OUT = list(range(20, 42))  # ..., odom_saturated, cop_outside
VR_PARAM = {name: 100 + k for k, name in enumerate(OdomParams.names()[:-2])}
VR2_INT = {"mode": 0, "n_joints": 1, "first_swing": 2, "odom_enable": 3}
VR3_INT = {"mode": 16, "n_joints": 200, "first_swing": 201, "odom_enable": 202}


@pytest.fixture(scope="module", params=["odom", "odom_fmi3"])
def fmu(request) -> Path:
    return shipped_fmu(request.param)


class Log:
    def __init__(self) -> None:
        self.records: list[str] = []

    def __call__(self, *args) -> None:
        self.records.append(args[-1].decode())


class Slave:
    """The same calls on an FMI 2 or FMI 3 slave of odom."""

    def __init__(self, fmu: Path, tmp_path: Path, name: str = "o"):
        d = tmp_path / name
        zipfile.ZipFile(fmu).extractall(d)
        md = fmpy.read_model_description(str(fmu))
        self.v3 = md.fmiVersion.startswith("3")
        cls = FMU3Slave if self.v3 else FMU2Slave
        self.s = cls(guid=md.guid, modelIdentifier="odom", unzipDirectory=str(d), instanceName=name)
        self.log = Log()
        if self.v3:  # FMI 3: messages reach the logger given at instantiation
            self.s.instantiate(logMessage=self.log)
        else:
            self.s.instantiate()
        self.ints = VR3_INT if self.v3 else VR2_INT
        self.set_r = self.s.setFloat64 if self.v3 else self.s.setReal
        self.get_r = self.s.getFloat64 if self.v3 else self.s.getReal
        self.set_i = self.s.setInt32 if self.v3 else self.s.setInteger
        self.get_i = self.s.getInt32 if self.v3 else self.s.getInteger

    def enter_init(self, params: dict) -> None:
        for k, v in params.items():
            if k in self.ints:
                self.set_i([self.ints[k]], [v])
            else:
                self.set_r([VR_PARAM[k]], [v])
        if self.v3:
            self.s.enterInitializationMode(startTime=0.0)
        else:
            self.s.setupExperiment(startTime=0.0)
            self.s.enterInitializationMode()

    def close(self) -> None:
        self.s.terminate()
        self.s.freeInstance()


def test_validates_and_meets_the_contract(fmu):
    assert validate_fmu(str(fmu)) == []
    spec = check_controller(fmu, 4, {"k1": 0.8, "first_swing": 1})
    assert spec.optional_inputs == ("foot_x", "crutch_x", "cop_x", "mode")
    assert spec.optional_real_vrs == {"foot_x": (12, 13), "crutch_x": (14,), "cop_x": (15,)}
    assert [g.name for g in spec.extra_outputs][:4] == ["q_ref", "qd_ref", "phase", "support"]
    with pytest.raises(Exception, match="n_joints = 4, the device has 2"):
        check_controller(fmu, 2, {})


def test_start_values_read_back_and_equal_the_python_defaults(fmu, tmp_path):
    md = fmpy.read_model_description(str(fmu))
    d = OdomParams()
    starts = {v.name: v for v in md.modelVariables}
    for name in OdomParams.names():
        assert type(getattr(d, name))(starts[name].start) == getattr(d, name), name
    s = Slave(fmu, tmp_path)
    s.enter_init({})
    for v in md.modelVariables:
        if v.causality in ("input", "parameter"):
            real = v.type in ("Real", "Float64")
            got = (s.get_r if real else s.get_i)([v.valueReference])[0]
            assert got == (float if real else int)(v.start), v.name
    s.s.exitInitializationMode()
    s.close()


def _inputs(t: float, ref: list[float]) -> tuple[list[float], list[float], list[float], float]:
    """A deterministic input sequence: joints lag the reference with a ripple, the support
    geometry moves forward, and the COP wanders through and beyond the desired areas."""
    q = [ref[4 + i] - 0.02 * math.sin(7.0 * t + i) for i in range(4)]
    qd = [0.1 * math.cos(5.0 * t + i) for i in range(4)]
    x = 0.045 * t  # the whole system walks forward
    foot_x = [x + 0.12 * math.sin(0.5 * t), x - 0.12 * math.sin(0.5 * t)]
    crutch_x = x + 0.35
    cop_x = x + 0.25 * math.sin(0.9 * t) + 0.05
    return q, qd, foot_x + [crutch_x], cop_x


PARAMS = dict(step_period_s=3.0, ramp_s=1.0, phi_rate_radps=2.0, first_swing=1)


@pytest.mark.parametrize("odom_enable", [1, 0])
def test_fmu_equals_python_reference_bit_for_bit(fmu, tmp_path, odom_enable):
    # 15 s: stand 0-0.5 s, walk (ramp, 2.5 gait cycles of 6 s), stand 8.0-8.3 s, walk again;
    # with ODOM off the COP monitor (cop_fraction, cop_error_m, cop_outside) still runs
    params = {**PARAMS, "odom_enable": odom_enable}
    s = Slave(fmu, tmp_path)
    s.enter_init(params)
    s.s.exitInitializationMode()
    ref = Odom(OdomParams(**params))
    out = [0.0] * len(VR_OUT)
    seen_support, seen_sat, seen_phi = set(), 0, {DLSP: 0, 1: 0, 2: 0}
    outside = {0.0: 0, 1.0: 0}
    for k in range(15_000):
        t = k * H
        mode = 0 if t < 0.5 or 8.0 <= t < 8.3 else 1
        q, qd, geo, cop = _inputs(t, out)
        s.set_r(VR_IN, [*q, *qd, 0.0, 0.0, 0.0, 0.0, *geo, cop])
        s.set_i([s.ints["mode"]], [mode])
        s.s.doStep(t, H)
        got = s.get_r(VR_OUT)
        want = ref.step(t, q, qd, geo[:2], geo[2], cop, mode)
        diff = [(i, a, b) for i, (a, b) in enumerate(zip(got, want, strict=True)) if a != b]
        assert diff == [], f"t={t}"
        out = got
        sup = int(got[13])
        seen_support.add(sup)
        seen_sat += got[20] == 1.0
        seen_phi[sup] += got[16] != 0.0 or got[17] != 0.0
        outside[got[21]] += 1  # cop_outside: 0 or 1 only
        if mode == 0:
            assert got[21] == 0.0
        else:  # outside: a required COP shift (cop_error_m keeps its value through a stand)
            assert got[21] == 0.0 or got[15] != 0.0
    s.close()
    # the sequence exercised every branch: both stances, DLSP, modifications, saturation,
    # the COP inside and outside its area
    assert seen_support == {0, 1, 2} and min(outside.values()) > 1000
    if odom_enable:
        assert min(seen_phi.values()) > 100 and seen_sat > 0
    else:
        assert max(seen_phi.values()) == 0 and seen_sat == 0


def test_fmi_simulate_fmu_runs_outside_exocosim(fmu):
    # fmpy's own co-simulation loop, inputs at their start values (standing COP at 0,
    # crutches 0.3 m ahead): the run completes and the outputs equal the reference's
    params = {"ramp_s": 0.5, "step_period_s": 2.0}
    res = fmpy.simulate_fmu(
        str(fmu), stop_time=4.0, step_size=H, output_interval=H, start_values=params
    )
    ref = Odom(OdomParams(**params))
    rows = [ref.step(j * H, [0.0] * 4, [0.0] * 4, [0.0, 0.0], 0.3, 0.0, 1) for j in range(4000)]
    for k in (1, 2, 600, 1500, 4000):  # row k: after doStep(t_{k-1}, h)
        want = rows[k - 1]
        assert (res[k]["tau_cmd[0]"], res[k]["q_ref[2]"]) == (want[0], want[6])
        assert (res[k]["phi[0]"], res[k]["support"]) == (want[18], want[13])
    assert max(abs(x) for x in res["phi[0]"]) > 0.01  # the COP at the foot: ODOM acted


def test_bad_parameters_rejected_naming_them(fmu, tmp_path):
    s = Slave(fmu, tmp_path)
    s.enter_init({"swing_end": 0.6})
    fn = "fmi3ExitInitializationMode" if s.v3 else "fmi2ExitInitializationMode"
    with pytest.raises(FMICallException, match=fn):
        s.s.exitInitializationMode()
    if s.v3:
        assert s.log.records[-1] == f"{fn}: need 0 <= swing_start < knee_flex_end < swing_end < 0.5"
    s.s.freeInstance()
    with pytest.raises(FMICallException):
        Slave(fmu, tmp_path, "o4").set_i([s.ints["first_swing"]], [2])
    with pytest.raises(ValueError, match="swing_start < knee_flex_end < swing_end < 0.5"):
        OdomParams(swing_end=0.6)
    with pytest.raises(ValueError, match="p_kgm must be finite and nonzero"):
        OdomParams(p_kgm=0.0)


def test_generated_files_are_current():
    import importlib.util

    src = Path(__file__).resolve().parents[2] / "fmus" / "odom"
    spec = importlib.util.spec_from_file_location("odom_variables", src / "variables.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for name, text in mod.generated().items():
        assert (src / name).read_text() == text, f"{name}: run python fmus/odom/variables.py"
    assert set(mod.FMU.sources) == {p.name for p in src.glob("*.c")}
