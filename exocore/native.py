"""Native code of the hot paths: the per-step Python modules compiled, and the C helpers.

Ground floor: imports nothing of the project, so that it can be installed before any module
it compiles (cosim/__init__.py calls :func:`install`).

**Compiled Python** (docs/decisions.md, "One source"): the modules in :data:`COMPILED` are
compiled from their own ``.py`` files with mypyc into one extension group, kept in a folder
named by :func:`group_key` -- a sha256 of every module's source, the interpreter, mypy's
version and the compiler flags -- under ``exocore/native/build/`` (or the user's cache folder
when that is read-only).  A meta-path finder loads them under their own names.  The first
import of one of them in a process decides for the whole group (a mix of compiled and plain
classes would fail mypyc's type checks): the cached build whose key matches the sources
now, else a fresh build (a one-line notice; 1-3 min, once per change of any source;
``make native`` does it before the tests and runs), else plain Python with a one-line
notice saying why (no mypy, no C compiler, a type error: the log is kept, and the failure is
remembered for these sources so that later processes do not try again).  An edited ``.py``
therefore never runs from an outdated build.  ``EXOCOSIM_NO_NATIVE=1`` runs plain
Python, silently: the reference (tests/test_golden.py runs both and requires the same bits).

**C helper** (docs/decisions.md, "The C that remains", gives its role): :func:`fmu_step`
returns the CPython extension compiled with the system C compiler from
``exocore/native/fmu_step.c`` into ``exocore/native/build/`` (again when the source is newer), or
``None`` when that is not possible or ``EXOCOSIM_NO_NATIVE`` is set; the caller then takes
its ctypes path: a controller FMU's SetReal / DoStep / GetReal in one call on fmpy's function
pointers (controller/fmu_adapter.py).  Like the compiled modules it is compiled without
fused multiply-add (``-ffp-contract=off``).
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.abc
import importlib.machinery
import importlib.util
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from types import ModuleType

HERE = Path(__file__).resolve().parent / "native"
ROOT = Path(__file__).resolve().parents[1]  # the folder holding the cosim, electrical packages
NO_NATIVE = "EXOCOSIM_NO_NATIVE"
EXT = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
_FP_FLAGS = "-ffp-contract=off"  # no fused multiply-add: the doubles of the Python statements

# -- compiled Python ---------------------------------------------------------------------
#: The modules compiled with mypyc (one group: calls between them are native).
COMPILED: tuple[str, ...] = (
    "electrical.thermal",
    "electrical.gear_compliance",
    "electrical.gear_no_load",
    "electrical.motor",
    "electrical.drive",
    "electrical.harmonic_drive",
    "electrical.battery",
    "electrical.system",
    "cosim.reductions",
    "cosim.cycle_metrics",
    "cosim.wiring",
    "canbus.bus",
    "canbus.nodes",
    "canbus.links",
)
GROUP = "exocosim"  # mypyc group name: the shared library is the module f"{GROUP}__mypyc"
_LIB = f"{GROUP}__mypyc"
_BUILDER = "1"  # bump when the build recipe below changes (part of the key)
_MYPY_FLAGS = ("--follow-imports=silent", "--ignore-missing-imports", "--python-version=3.11")
# the build runs in a child process: mypy and setuptools stay out of the simulator
_BUILD_SCRIPT = """
import sys
from mypyc.build import mypycify
from setuptools import setup
group, paths = sys.argv[1], sys.argv[2:]
setup(name="exocosim-compiled", script_args=["build_ext", "--inplace", "--quiet"],
      ext_modules=mypycify(paths, opt_level="3", group_name=group))
"""


def source_path(module: str) -> Path:
    """The ``.py`` file of one of the :data:`COMPILED` modules."""
    return ROOT.joinpath(*module.split(".")).with_suffix(".py")


def _mypy_version() -> str | None:
    """mypy's version (its version.py, read without importing mypy: a cheap lookup at every
    start-up), or None when mypy is not installed."""
    try:
        spec = importlib.util.find_spec("mypy")
    except (ImportError, ValueError):
        return None
    if spec is None or spec.origin is None:
        return None
    try:
        text = Path(spec.origin).with_name("version.py").read_text()
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith("__version__"):
            return line.split("=", 1)[1].strip().strip("\"'")
    return None


def group_key(modules: Sequence[str] = COMPILED, mypy: str | None = "") -> str:
    """sha256 (hex, 16 digits) of what a build depends on: the sources, their names, the
    interpreter and its ABI, mypy's version and the build recipe."""
    h = hashlib.sha256()
    mypy = _mypy_version() if mypy == "" else mypy
    for part in (_BUILDER, sys.version, EXT, str(mypy), _FP_FLAGS, *_MYPY_FLAGS):
        h.update(part.encode() + b"\0")
    for name in modules:
        h.update(name.encode() + b"\0" + source_path(name).read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _build_roots() -> list[Path]:
    """Where builds are kept: beside the sources, else (a read-only install) the user's cache
    folder -- ``EXOCOSIM_CACHE`` when set, as for the FMUs (controller/shipped.py)."""
    base = os.environ.get("EXOCOSIM_CACHE")
    cache = Path(base) if base else Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return [HERE / "build", cache / ("" if base else "exocosim") / "compiled"]


def _so(folder: Path, module: str) -> Path:
    """Where a build in ``folder`` has the extension of ``module`` (its package path)."""
    *package, leaf = module.split(".")
    return folder.joinpath(*package, leaf + EXT)


def _group_files(folder: Path) -> list[Path]:
    return [_so(folder, m) for m in (_LIB, *COMPILED)]


def _complete(folder: Path) -> bool:
    return all(f.is_file() for f in _group_files(folder))


@contextlib.contextmanager
def _locked(root: Path) -> Iterator[None]:
    """One builder at a time per build folder (others wait, then find its result)."""
    root.mkdir(parents=True, exist_ok=True)
    with open(root / "compiled.lock", "a") as f:
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX: no lock
            yield
            return
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def build(
    key: str | None = None, root: Path | None = None, retry: bool = False
) -> tuple[Path | None, str]:
    """The folder of the compiled group for the sources now (built if missing), or None and
    the reason in one line.  A failed build is remembered for its key (no compiler: every
    process would try again), until the sources change or ``retry`` (``make native``)."""
    mypy = _mypy_version()
    if mypy is None:
        return None, "mypy (mypyc) is not installed"
    key = key or group_key(mypy=mypy)
    roots = [root] if root is not None else _build_roots()
    for r in roots:  # an existing build (or a failed one) anywhere
        if _complete(r / f"compiled-{key}"):
            return r / f"compiled-{key}", "cached"
        failed = r / f"compiled-{key}.failed"
        if not retry and failed.is_file():
            again = f"remembered: `make native` or removing {failed} tries again"
            return None, f"{failed.read_text().strip()} ({again})"
    why = "no writable build folder"
    for r in roots:
        try:
            with _locked(r):
                final = r / f"compiled-{key}"
                if _complete(final):  # another process built it while we waited
                    return final, "cached"
                print(
                    f"exocosim: compiling {len(COMPILED)} hot-path modules with mypyc into "
                    f"{final} (no build of their sources yet; 1-3 min, once)",
                    file=sys.stderr,
                    flush=True,
                )
                ok, why = _run_mypyc(r, key)
                for old in r.glob("compiled-*"):  # earlier sources' builds and failures
                    if old.name == final.name:
                        continue
                    if old.is_dir():
                        shutil.rmtree(old, ignore_errors=True)
                    elif old.suffix == ".failed":
                        old.unlink()
                if ok:
                    return final, "built"
                (r / f"compiled-{key}.failed").write_text(why + "\n")
                return None, why
        except OSError as err:  # read-only folder: try the next
            why = f"cannot write {r} ({err.strerror})"
    return None, why


def _run_mypyc(root: Path, key: str) -> tuple[bool, str]:
    tmp = Path(tempfile.mkdtemp(prefix=f"tmp-{key}-", dir=root))
    for m in COMPILED:  # build_ext --inplace writes into the packages' folders
        _so(tmp, m).parent.mkdir(parents=True, exist_ok=True)
    log = root / "compiled-build.log"
    env = dict(os.environ)
    env["CFLAGS"] = f"{env.get('CFLAGS', '')} {_FP_FLAGS}".strip()
    args = [GROUP, *_MYPY_FLAGS, f"--cache-dir={root / 'mypy-cache'}"]
    args += [str(source_path(m)) for m in COMPILED]
    try:
        res = subprocess.run(
            [sys.executable, "-c", _BUILD_SCRIPT, *args],
            cwd=tmp,
            env=env,
            capture_output=True,
            text=True,
            timeout=900,
        )
        log.write_text(f"$ mypyc {' '.join(args)}\n{res.stdout}\n{res.stderr}")
        if res.returncode != 0 or not _complete(tmp):
            lines = (res.stdout + res.stderr).splitlines()
            first = next((ln for ln in lines if "error:" in ln), f"exit status {res.returncode}")
            return False, f"the mypyc build failed: {first.strip()} (log: {log})"
        for junk in ("build", ".mypy_cache"):
            shutil.rmtree(tmp / junk, ignore_errors=True)
        os.rename(tmp, root / f"compiled-{key}")  # atomic: others see all or nothing
        return True, "built"
    except (OSError, subprocess.SubprocessError) as err:
        return False, f"the mypyc build failed: {err}"
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


class _Finder(importlib.abc.MetaPathFinder):
    """Loads the :data:`COMPILED` modules (and their group's shared library) from the
    build for the sources now; nothing when plain Python runs."""

    def __init__(self) -> None:
        self.folder: Path | None = None
        self.decided = False
        self.reason = ""

    def _decide(self) -> Path | None:
        if not self.decided:
            self.decided = True
            if os.environ.get(NO_NATIVE):
                self.reason = f"{NO_NATIVE} is set"
            else:
                self.folder, self.reason = build()
                if self.folder is None:
                    print(
                        f"exocosim: plain Python for the hot paths (slower): {self.reason}",
                        file=sys.stderr,
                        flush=True,
                    )
        return self.folder

    def find_spec(self, fullname: str, path=None, target=None):  # noqa: ANN001 (protocol)
        if fullname != _LIB and fullname not in COMPILED:
            return None
        folder = self._decide()
        if folder is None:
            return None  # the ordinary finders import the .py
        so = _so(folder, fullname)
        loader = importlib.machinery.ExtensionFileLoader(fullname, str(so))
        return importlib.util.spec_from_file_location(fullname, so, loader=loader)


_FINDER = _Finder()


def install() -> None:
    """Put the finder first on ``sys.meta_path`` (idempotent); before any compiled module
    is imported (cosim/__init__.py)."""
    if _FINDER not in sys.meta_path:
        sys.meta_path.insert(0, _FINDER)


def compiled_status() -> dict[str, bool]:
    """For each :data:`COMPILED` module imported so far: whether it runs compiled."""
    return {
        name: isinstance(
            getattr(sys.modules[name], "__loader__", None), importlib.machinery.ExtensionFileLoader
        )
        for name in COMPILED
        if name in sys.modules
    }


# -- C helpers --------------------------------------------------------------------------
_MODULES: dict[str, ModuleType | None] = {}


def _build(name: str) -> ModuleType | None:
    """Compile (if needed) and import exocore/native/<name>.c as the extension module _<name>."""
    src = HERE / f"{name}.c"
    mod = f"_{name}"
    so = HERE / "build" / (mod + EXT)
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    include = sysconfig.get_paths().get("include")
    if not so.is_file() or so.stat().st_mtime < src.stat().st_mtime:
        if cc is None or not include or not (Path(include) / "Python.h").is_file():
            return None
        try:
            so.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(suffix=".so", dir=so.parent)
            os.close(fd)
            flags = ["-O2", _FP_FLAGS, "-fPIC", "-shared", f"-I{include}"]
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
        _MODULES[name] = None if os.environ.get(NO_NATIVE) else _build(name)
    return _MODULES[name]


def fmu_step() -> ModuleType | None:
    """The ``_fmu_step`` extension (exocore/native/fmu_step.c: a controller FMU's step in one
    call), or None: use the ctypes path."""
    return _module("fmu_step")


def main(args: Sequence[str]) -> int:
    """``build``: build (or find) the compiled group and say which (make native); ``status``:
    whether the build for the sources now exists."""
    args = list(args)
    if args not in (["build"], ["status"]):
        print("usage: main(['build']) or main(['status'])", file=sys.stderr)
        return 2
    if os.environ.get(NO_NATIVE):
        print(f"exocosim: {NO_NATIVE} is set: plain Python, nothing to build")
        return 0
    if args == ["status"]:
        key = group_key()
        found = [r / f"compiled-{key}" for r in _build_roots() if _complete(r / f"compiled-{key}")]
        print(f"exocosim: compiled group {key}: {found[0] if found else 'not built'}")
        return 0
    folder, reason = build(retry=True)
    if folder is None:
        print(f"exocosim: plain Python for the hot paths (slower): {reason}")
    else:
        print(f"exocosim: compiled hot-path modules ({reason}): {folder}")
    return 0
