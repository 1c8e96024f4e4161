"""Fixtures shared by all tests: the crash-on-demand controller FMU (tests/fmus/crash_fmu.py)
and the bench scripts as modules (bench/*.py, for tests of what they compute).

pytest runs with --import-mode=importlib, so the helper module is loaded by its path.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest


def _load_crash_helper():
    name = "exocosim_tests_crash_fmu"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            name, Path(__file__).parent / "fmus" / "crash_fmu.py"
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


crash_helper = _load_crash_helper()


@pytest.fixture(scope="session")
def crash_fmu(request, tmp_path_factory) -> Path:
    """The crash FMU (pd_trajectory + crash shim), built once per source version into the
    pytest cache (a session temp dir without the cache plugin); skips without cc / objcopy."""
    cache = getattr(request.config, "cache", None)
    out = cache.mkdir("crash_fmu") if cache is not None else tmp_path_factory.mktemp("crash_fmu")
    try:
        return crash_helper.build_crash_fmu(out)
    except crash_helper.ToolMissing as err:
        pytest.skip(str(err))


@pytest.fixture
def crash_scenario():
    """``crash_scenario(tmp_path, fmu, at_s, kind, duration_s) -> (scenario path, env)``."""
    return crash_helper.crash_scenario


BENCH = Path(__file__).resolve().parents[1] / "bench"


@pytest.fixture(scope="session")
def bench_script():
    """``bench_script(name)``: bench/NAME.py loaded as a module (once a session), with bench/
    on sys.path while it loads, as when it runs as a script (its sibling imports)."""

    def load(name: str):
        key = f"exocosim_bench_{name}"
        if key not in sys.modules:
            spec = importlib.util.spec_from_file_location(key, BENCH / f"{name}.py")
            module = importlib.util.module_from_spec(spec)
            sys.modules[key] = module  # before it runs: its dataclasses look themselves up
            sys.path.insert(0, str(BENCH))
            try:
                spec.loader.exec_module(module)
            except BaseException:
                del sys.modules[key]
                raise
            finally:
                sys.path.remove(str(BENCH))
        return sys.modules[key]

    return load
