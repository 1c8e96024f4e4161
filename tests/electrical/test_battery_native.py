"""Battery.step / outputs in C (cosim/native/battery.c) against the Python statements: the
same state, bit for bit, after every step of a random current profile that discharges,
charges, crosses table segments, heats the pack and trips the cutoff."""

from __future__ import annotations

import random

import pytest

import electrical.battery as battery
from electrical.battery import Battery, BatteryParams
from electrical.parameters import load_part
from electrical.system import PARTS_DIR

P6 = load_part(PARTS_DIR / "lipo_6s_10ah.yaml", BatteryParams)


def _state(b: Battery) -> str:
    names = [n for n in Battery.__slots__ if n not in ("__dict__", "p", "thermal")]
    return repr([getattr(b, n) for n in names] + [b.thermal.t_degC, b.outputs()])


@pytest.mark.parametrize("soc0", [0.95, 0.12])
def test_c_step_equals_python(monkeypatch, soc0):
    if battery._c is None:
        pytest.skip("no C compiler or Python headers: the Python code runs")
    c, py = Battery(P6, soc0=soc0, t0_degC=20.0), Battery(P6, soc0=soc0, t0_degC=20.0)
    rng = random.Random(4)
    h = 1e-3
    for k in range(6000):
        if k % 1000 == 999:
            h = rng.choice((1e-3, 5e-4, 2.0))  # the ZOH factors' refresh; long steps
        i = rng.choice((rng.uniform(-15, 60), 120.0, -20.0))
        for b, native in ((c, battery._c), (py, None)):
            monkeypatch.setattr(battery, "_c", native)
            b.step(i, h, 25.0)
        monkeypatch.setattr(battery, "_c", None)
        ref = _state(py)
        monkeypatch.undo()
        assert _state(c) == ref, k
    assert c.cutoff or soc0 > 0.5  # the low start trips the cutoff on the way
