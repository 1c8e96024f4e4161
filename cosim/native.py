"""Small C helpers of the simulator's hot paths, built on demand (cosim/native/*.c).

Each function below returns one CPython extension, compiled with the system C compiler
against this interpreter's headers into ``cosim/native/build/`` the first time it is needed
(and again when its source or ``slots.h`` is newer), or ``None`` when that is not possible (no
compiler or headers, a read-only install) or ``EXOCOSIM_NO_NATIVE`` is set: the callers then
run their Python code, which gives the same numbers bit for bit (the C code repeats it
statement by statement; tests compare both).  The extensions:

- ``can_frames``: exact bit counts of classic and CAN FD frames (cosim/can_bus.py twins), the
  fast bus mode's send, schedules and cache-hit replay, the DBC codec, python-can messages,
  the router, the DBC nodes' per-frame methods, NativeLink.begin_step, the master's drive loop;
- ``joints``: the per-joint loops of the electrical step (electrical/system.py);
- ``electrical_step``: the tail of ElectricalSystem.step; ``battery``: Battery.step / outputs;
- ``fmu_step``: a controller FMU's step in one call (controller/fmu_adapter.py);
- ``observers``: the per-step updates of the cycle metrics and the online checks;
- ``wiring``: the master's element copies between port lists.

``slots.h`` reads and writes the Python objects' attributes at their member-slot offsets
(the hot classes declare ``__slots__``): generic attribute lookups from C cost as much as
Python 3.11's own (docs/decisions.md, "C twins on slots").
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import shutil
import subprocess
import sysconfig
import tempfile
from pathlib import Path
from types import ModuleType

HERE = Path(__file__).resolve().parent / "native"
_MODULES: dict[str, ModuleType | None] = {}


def _build(name: str) -> ModuleType | None:
    """Compile (if needed) and import cosim/native/<name>.c as the extension module _<name>."""
    src = HERE / f"{name}.c"
    mod = f"_{name}"
    so = HERE / "build" / (mod + (sysconfig.get_config_var("EXT_SUFFIX") or ".so"))
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    include = sysconfig.get_paths().get("include")
    newest = max(f.stat().st_mtime for f in (src, *HERE.glob("*.h")))  # slots.h
    if not so.is_file() or so.stat().st_mtime < newest:
        if cc is None or not include or not (Path(include) / "Python.h").is_file():
            return None
        try:
            so.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(suffix=".so", dir=so.parent)
            os.close(fd)
            # no fused multiply-add: the same doubles as the Python twins
            flags = ["-O2", "-ffp-contract=off", "-fPIC", "-shared", f"-I{include}"]
            res = subprocess.run(
                [cc, *flags, "-o", tmp, str(src), "-lm"],
                capture_output=True,
                text=True,
                timeout=120,
            )
            if res.returncode != 0:
                os.unlink(tmp)
                return None
            os.replace(tmp, so)  # atomic: concurrent builders never see a partial file
        except (OSError, subprocess.SubprocessError):  # read-only install, no compiler, ...
            return None
    try:
        loader = importlib.machinery.ExtensionFileLoader(mod, str(so))
        spec = importlib.util.spec_from_file_location(mod, so, loader=loader)
        if spec is None:
            return None
        module = importlib.util.module_from_spec(spec)
        loader.exec_module(module)
        return module
    except (ImportError, OSError):
        return None


def _module(name: str) -> ModuleType | None:
    if name not in _MODULES:
        _MODULES[name] = None if os.environ.get("EXOCOSIM_NO_NATIVE") else _build(name)
    return _MODULES[name]


def can_frames() -> ModuleType | None:
    """The ``_can_frames`` extension (module docstring), or None: use the Python path."""
    return _module("can_frames")


def joints() -> ModuleType | None:
    """The ``_joints`` extension (module docstring), or None: use the Python path."""
    return _module("joints")


def fmu_step() -> ModuleType | None:
    """The ``_fmu_step`` extension (cosim/native/fmu_step.c: a controller FMU's step in one
    call), or None: use the ctypes path."""
    return _module("fmu_step")


def observers() -> ModuleType | None:
    """The ``_observers`` extension (cosim/native/observers.c: the per-step updates of the
    cycle metrics and the online checks), or None: use the Python loops."""
    return _module("observers")


def wiring() -> ModuleType | None:
    """The ``_wiring`` extension (cosim/native/wiring.c: the master's port copies in one
    call), or None: use the Python loop (cosim/master.py ``_copy``)."""
    return _module("wiring")


def battery() -> ModuleType | None:
    """The ``_battery`` extension (cosim/native/battery.c: Battery.step and outputs), or
    None: use the Python code."""
    return _module("battery")


def electrical_step() -> ModuleType | None:
    """The ``_electrical_step`` extension (cosim/native/electrical_step.c: the tail of
    ElectricalSystem.step), or None: use the Python statements."""
    return _module("electrical_step")
