"""Small C helpers of the simulator's hot paths, built on demand (cosim/native/*.c).

``can_frames()`` returns the CPython extension ``_can_frames`` (cosim/native/can_frames.c:
exact bit counts of classic and CAN FD frames, the twin of cosim/can_bus.py ``frame_bits`` /
``fd_bits``, and the fast bus mode's ``send``), compiled with the system C compiler against
this interpreter's headers into ``cosim/native/build/`` the first time it is needed (and again
when the source is newer), or ``None`` when that is not possible (no compiler or headers, a
read-only install) or ``EXOCOSIM_NO_NATIVE`` is set: the callers then use the Python
implementation, which gives the same numbers (tests/cosim/test_can_native.py).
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
    if not so.is_file() or so.stat().st_mtime < src.stat().st_mtime:
        if cc is None or not include or not (Path(include) / "Python.h").is_file():
            return None
        try:
            so.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(suffix=".so", dir=so.parent)
            os.close(fd)
            res = subprocess.run(
                [cc, "-O2", "-fPIC", "-shared", f"-I{include}", "-o", tmp, str(src)],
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


def can_frames() -> ModuleType | None:
    """The ``_can_frames`` extension (module docstring), or None: use the Python path."""
    if "can_frames" not in _MODULES:
        off = os.environ.get("EXOCOSIM_NO_NATIVE")
        _MODULES["can_frames"] = None if off else _build("can_frames")
    return _MODULES["can_frames"]
