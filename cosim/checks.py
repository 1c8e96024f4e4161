"""Scenario checks: limits on signals, evaluated online (an observer) or from an MCAP file.

Each check reduces a signal (one field, or every element of a vector port) over time with
``final``, ``min``, ``max``, ``max_abs`` or ``mean`` and compares each element with the
check's ``min`` / ``max``.  It fails when any element is outside; the verdict reports the
worst element and by how much it misses the limit.  Online checks see every step (full
rate); offline checks see the recorded samples only.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass
from pathlib import Path

from cosim.scenario import CheckSpec


@dataclass(frozen=True)
class Verdict:
    name: str
    signal: str
    reduce: str
    value: float  # worst element's reduced value (nan when no samples)
    element: str
    min: float | None
    max: float | None
    passed: bool
    samples: int
    message: str
    severity: str = "fail"  # "warn": a miss is reported but does not fail the run

    @property
    def ok(self) -> bool:
        """True unless the check missed its limit with severity "fail"."""
        return self.passed or self.severity == "warn"

    @property
    def label(self) -> str:
        return "PASS" if self.passed else ("WARN" if self.severity == "warn" else "FAIL")

    def to_dict(self) -> dict:
        return asdict(self)


class _Reducer:
    """One element's running reduction; ``add`` is the kind's own method (bound once, so the
    per-step call does no dispatch on the kind: the checks read every element every step)."""

    __slots__ = ("kind", "acc", "n", "add")

    def __init__(self, kind: str):
        self.kind = kind
        self.n = 0
        self.acc = {
            "final": math.nan,
            "min": math.inf,
            "max": -math.inf,
            "max_abs": 0.0,
            "mean": 0.0,
        }[kind]
        self.add = {
            "final": self._final,
            "min": self._min,
            "max": self._max,
            "max_abs": self._max_abs,
            "mean": self._sum,
        }[kind]

    def _final(self, v: float) -> None:
        self.n += 1
        self.acc = v

    def _min(self, v: float) -> None:
        self.n += 1
        if v < self.acc or v != v:
            self.acc = v

    def _max(self, v: float) -> None:
        self.n += 1
        if v > self.acc or v != v:
            self.acc = v

    def _max_abs(self, v: float) -> None:
        self.n += 1
        a = abs(v)
        if a > self.acc or v != v:
            self.acc = a

    def _sum(self, v: float) -> None:
        self.n += 1
        self.acc += v

    def value(self) -> float:
        if self.n == 0:
            return math.nan
        return self.acc / self.n if self.kind == "mean" else self.acc


def judge(spec: CheckSpec, values: dict[str, float], samples: int) -> Verdict:
    """Verdict from the reduced value of every element of the check's signal."""
    if not values or samples == 0:
        return Verdict(
            spec.name,
            spec.signal,
            spec.reduce,
            math.nan,
            "",
            spec.min,
            spec.max,
            False,
            0,
            f"{spec.name}: no samples of {spec.signal}",
            spec.severity,
        )
    worst_name, worst_val, worst_miss = "", math.nan, -math.inf
    for name, v in values.items():
        miss = -math.inf
        if math.isnan(v):
            miss = math.inf
        if spec.max is not None:
            miss = max(miss, v - spec.max)
        if spec.min is not None:
            miss = max(miss, spec.min - v)
        if miss > worst_miss or worst_name == "":
            worst_name, worst_val, worst_miss = name, v, miss
    passed = worst_miss <= 0.0
    limits = " and ".join(
        s
        for s in (
            f">= {spec.min:g}" if spec.min is not None else "",
            f"<= {spec.max:g}" if spec.max is not None else "",
        )
        if s
    )
    what = f"{spec.reduce}({worst_name}) = {worst_val:.6g}, required {limits}"
    if passed:
        msg = f"{spec.name}: {what} (margin {-worst_miss + 0.0:.4g})"
    else:
        msg = f"{spec.name}: {what}, off by {worst_miss:.4g}"
    return Verdict(
        spec.name,
        spec.signal,
        spec.reduce,
        worst_val,
        worst_name,
        spec.min,
        spec.max,
        passed,
        samples,
        msg,
        spec.severity,
    )


class CheckObserver:
    """Online evaluation: reads its sources after every step (read-only observer)."""

    def __init__(self, specs: tuple[CheckSpec, ...], sources: list[list[tuple[str, list, int]]]):
        """``sources[i]`` lists (element name, value list, index) for ``specs[i]``."""
        self.specs = specs
        self._sources = sources
        self._reducers = [
            [_Reducer(s.reduce) for _ in src] for s, src in zip(specs, sources, strict=True)
        ]
        # one flat row per element: (after_s, the reducer's add, value list, index)
        self._rows = [
            (spec.after_s, red.add, values, idx)
            for spec, reds, src in zip(specs, self._reducers, sources, strict=True)
            for red, (_, values, idx) in zip(reds, src, strict=True)
        ]

    def update(self, t: float) -> None:
        for after, add, values, idx in self._rows:
            if t >= after:
                add(values[idx])

    def verdicts(self) -> list[Verdict]:
        out = []
        for spec, reds, src in zip(self.specs, self._reducers, self._sources, strict=True):
            vals = {name: r.value() for r, (name, _, _) in zip(reds, src, strict=True)}
            out.append(judge(spec, vals, reds[0].n if reds else 0))
        return out


def evaluate_recorded(specs: tuple[CheckSpec, ...], topics: dict) -> list[Verdict]:
    """Evaluate checks on recorded samples (``cosim.results.RunData.topics``)."""
    out = []
    for spec in specs:
        group, port = spec.signal.split(".", 1)
        td = topics.get(group)
        names = td.select(port) if td is not None else []
        vals: dict[str, float] = {}
        n = 0
        for name in names:
            red = _Reducer(spec.reduce)
            col = td.column(name)
            for t, v in zip(td.t_s, col, strict=True):
                if t >= spec.after_s:
                    red.add(float(v))
            vals[name] = red.value()
            n = red.n
        out.append(judge(spec, vals, n))
    return out


def write_junit(path: Path, verdicts: list[Verdict], suite: str) -> None:
    """JUnit XML report: one test case per check, for CI systems."""
    fails = sum(not v.ok for v in verdicts)
    ts = ET.Element("testsuite", name=suite, tests=str(len(verdicts)), failures=str(fails))
    for v in verdicts:
        tc = ET.SubElement(ts, "testcase", classname=suite, name=v.name)
        if not v.ok:
            ET.SubElement(tc, "failure", message=v.message).text = v.message
        else:
            ET.SubElement(tc, "system-out").text = f"{v.label} {v.message}"
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(ts).write(path, encoding="utf-8", xml_declaration=True)
