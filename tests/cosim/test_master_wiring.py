"""The master's port copies (cosim/master.py _wire_plans): the C copy (cosim/native/wiring.c)
equals the Python loop, and a bad plan changes nothing."""

from __future__ import annotations

import random

import pytest

from cosim import master


@pytest.fixture()
def c_copy():
    if master._c_copy is None:
        pytest.skip("no C compiler or Python headers: the Python loop runs")
    return master._c_copy


def _plan(rng: random.Random, lists: list[list]) -> tuple:
    out = []
    for _ in range(40):
        d, s = rng.choice(lists), rng.choice(lists)
        out.append((d, rng.randrange(len(d)), s, rng.randrange(len(s))))
    return tuple(out)


def test_c_copy_equals_the_python_loop(c_copy):
    rng = random.Random(2)
    a = [[rng.random() for _ in range(n)] for n in (3, 7, 12)]
    b = [list(x) for x in a]
    plan_a = _plan(random.Random(9), a)
    plan_b = tuple((b[a.index(d)], i, b[a.index(s)], j) for d, i, s, j in plan_a)
    c_copy(plan_a)
    master._copy(plan_b)
    assert a == b
    assert any(x is y for x in a[0] for y in a[1] + a[2])  # the same objects, not copies


def test_c_copy_rejects_a_bad_plan_before_copying(c_copy):
    dst, src = [0.0, 0.0], [1.0, 2.0]
    with pytest.raises(IndexError, match="entry 1"):
        c_copy(((dst, 0, src, 0), (dst, 0, src, 5)))
    with pytest.raises(TypeError, match="entry 1"):
        c_copy(((dst, 1, src, 1), (dst, 0, (1.0,), 0)))
    assert dst == [0.0, 0.0]
