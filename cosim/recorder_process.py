"""The MCAP recorder in a child process: recording off the simulation's core.

Serialising a sample (protobuf) and adding it to the MCAP chunk (the ``mcap`` writer, pure
Python) costs ~10-20 us per message, i.e. ~10 us per 1 ms step for the LIPE groups at 100 Hz
and ~100 us at full rate.  A recorder is an observer (libcosim's split): nothing in the
simulation waits for it, so :class:`RecorderProcess` forwards the calls of
:class:`cosim.recorder.McapRecorder` -- same methods, same file, byte for byte -- in batches
through a pipe to a forked child process, which runs the real recorder on the other core.
The master's part is the sample's values -- one row of doubles for all groups
(``write_row``), which the pipe carries as bytes -- and one pickle per batch (~1 us per step
at 100 Hz).

Nothing is lost when the master fails: ``close()`` (the master always calls it, also after
errors and Ctrl-C) sends what is left and waits for the child to finish the file; if the
master process dies without it, the child sees the pipe close and finishes the file itself.
The child ignores Ctrl-C and SIGTERM (the master handles them; at interpreter exit an open
recorder is closed).  A recording error in the child (disk
full, ...) stops the run at the next batch with the child's message.

:func:`open_recorder` chooses: the child process where ``fork`` is available and the run is
in the main thread, else (or with ``EXOCOSIM_INLINE_RECORDER=1``) the recorder in-process.
"""

from __future__ import annotations

import atexit
import json
import multiprocessing
import multiprocessing.util  # noqa: F401 - registers its exit handler before ours (below)
import os
import signal
import threading
import weakref
from array import array
from pathlib import Path

from cosim.recorder import McapRecorder, SignalGroup, frame_rows

# MCAP messages per pipe message (one pickle): ~43 recorded samples of the LIPE groups (one
# write_row is a message per group) -- what a killed master process loses at most
BATCH_MESSAGES = 256
CLOSE_TIMEOUT_S = 600.0  # the child finishes the file (last chunk, summary section)
_WRITE, _FRAMES, _JSON, _META, _ROW = range(5)


_OPEN: weakref.WeakSet = weakref.WeakSet()  # recorders not closed yet


@atexit.register
def _close_open_recorders() -> None:
    """Interpreter exit with a recorder still open: let its child finish the file (runs
    before multiprocessing's own exit handler, which would terminate the child)."""
    for rec in list(_OPEN):
        try:
            rec.close()
        except RecordingError:
            pass


class RecordingError(OSError):
    """The recorder's child process failed (its message names the cause)."""


def open_recorder(
    path: Path,
    groups: list[SignalGroup],
    metadata: dict[str, dict[str, str]],
    chunk_size_bytes: int = 1 << 20,
):
    """A :class:`RecorderProcess` or, where that is not possible, a :class:`McapRecorder`."""
    if (
        os.environ.get("EXOCOSIM_INLINE_RECORDER")
        or "fork" not in multiprocessing.get_all_start_methods()
        or threading.current_thread() is not threading.main_thread()
    ):
        return McapRecorder(path, groups, metadata, chunk_size_bytes)
    return RecorderProcess(path, groups, metadata, chunk_size_bytes)


def _serve(conn, parent_end, path, groups, metadata, chunk_size_bytes) -> None:
    """The child: a McapRecorder fed from the pipe until None or the pipe closes."""
    # Ctrl-C and a SIGTERM to the process group are the master's to handle: it closes the
    # recorder (or dies, and the pipe closes)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    parent_end.close()  # the fork's copy of the master's end: else the pipe never closes
    try:
        rec = McapRecorder(path, groups, metadata, chunk_size_bytes)
    except Exception as err:  # noqa: BLE001 - reported to the master, which raises it
        conn.send(f"{type(err).__name__}: {err}")
        return
    conn.send(None)  # ready
    error = None
    width = sum(len(g.fields) for g in groups)  # of a write_row row
    try:
        while True:
            try:
                batch = conn.recv()
            except EOFError:  # the master died: finish the file with what arrived
                break
            if batch is None:
                break
            batch, rows = batch  # rows: the batch's write_row values, row after row
            r = 0
            for op in batch:
                kind = op[0]
                if kind == _ROW:
                    rec.write_row(op[1], rows[r : r + width])
                    r += width
                elif kind == _WRITE:
                    rec.write(op[1], op[2], op[3])
                elif kind == _FRAMES:
                    rec.write_frame_rows(op[1], op[2])
                elif kind == _JSON:
                    rec.write_json_bytes(op[1], op[2], op[3])
                else:
                    rec.add_metadata(op[1], op[2])
    except Exception as err:  # noqa: BLE001 - reported below
        error = f"{type(err).__name__}: {err}"
    try:
        rec.close()
    except Exception as err:  # noqa: BLE001
        error = error or f"{type(err).__name__}: {err}"
    try:
        conn.send(error)
    except OSError:  # the master is gone
        pass


class RecorderProcess:
    """:class:`McapRecorder`'s interface; the writing happens in a child process."""

    def __init__(
        self,
        path: Path,
        groups: list[SignalGroup],
        metadata: dict[str, dict[str, str]],
        chunk_size_bytes: int = 1 << 20,
    ):
        self.path = path
        self.groups = groups
        self.messages_written = 0
        self._ops: list[tuple] = []
        self._rows = array("d")  # the values of the batch's write_row calls, concatenated
        self._batch_messages = 0
        self._closed = False
        ctx = multiprocessing.get_context("fork")
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(
            target=_serve,
            args=(child, self._conn, path, groups, metadata, chunk_size_bytes),
            name="exocosim-recorder",
            daemon=True,
        )
        self._proc.start()
        child.close()
        _OPEN.add(self)
        ready = self._reply()
        if ready is not None:  # the file could not be opened: the same error as in-process
            self._proc.join()
            self._closed = True
            self._conn.close()
            _OPEN.discard(self)
            raise RecordingError(f"recording to {path}: {ready}")

    def _reply(self):
        try:
            return self._conn.recv()
        except EOFError:
            return f"the recorder process ended (exit code {self._proc.exitcode})"

    def _add(self, op: tuple, messages: int) -> None:
        self._ops.append(op)
        self.messages_written += messages
        self._batch_messages += messages
        if self._batch_messages >= BATCH_MESSAGES:
            self._flush()

    def write(self, group_index: int, t_ns: int, values: list[float]) -> None:
        """Record one sample of a group (``values``: a list the caller does not reuse)."""
        self._add((_WRITE, group_index, t_ns, values), 1)

    def write_row(self, t_ns: int, row) -> None:
        """One sample of every group (`McapRecorder.write_row`): the values go into the
        batch's array of doubles (one copy; the pipe carries them as bytes, not as pickled
        floats)."""
        self._rows.extend(row)
        self._add((_ROW, t_ns), len(self.groups))

    def write_can(self, frames, offset_s: float) -> None:
        rows = frame_rows(frames)
        self._add((_FRAMES, rows, offset_s), len(rows))

    def write_json(self, topic: str, t_ns: int, data: dict) -> None:
        self._add((_JSON, topic, t_ns, json.dumps(data).encode()), 1)  # serialised now

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        self._ops.append((_META, name, {k: str(v) for k, v in data.items()}))

    def _flush(self) -> None:
        ops, self._ops = self._ops, []
        rows, self._rows = self._rows, array("d")
        self._batch_messages = 0
        if self._conn.poll():  # the child stopped early and said why
            raise RecordingError(f"recording to {self.path} failed: {self._reply()}")
        try:
            self._conn.send((ops, rows))
        except OSError as err:
            raise RecordingError(
                f"recording to {self.path} failed: the recorder process ended "
                f"(exit code {self._proc.exitcode}): {err}"
            ) from err

    def close(self) -> None:
        """Send what is left, let the child finish the file, wait for it (idempotent)."""
        if self._closed:
            return
        self._closed = True
        error = None
        try:
            if self._ops:
                self._flush()
            self._conn.send(None)
        except (RecordingError, OSError) as err:
            error = str(err)
        if self._conn.poll(CLOSE_TIMEOUT_S):
            reply = self._reply()
            error = error or reply
        else:
            error = error or f"the recorder process did not finish in {CLOSE_TIMEOUT_S:.0f} s"
            self._proc.kill()
        self._proc.join()
        self._conn.close()
        _OPEN.discard(self)
        if error:
            raise RecordingError(
                error if str(self.path) in error else f"recording to {self.path}: {error}"
            )
