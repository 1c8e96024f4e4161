"""The C bit counts of the bus (cosim/native/can_frames.c) equal the Python references
frame_bits / fd_bits (= len(frame_bitstream), fd_frame_bits) frame for frame, its fast-mode
``push`` declines what the Python path must reject, and both bus modes deliver the same with
and without it."""

from __future__ import annotations

import random

import can
import pytest

from cosim import native
from cosim.can_bus import FD_SIZES, CanBus, fd_bits, fd_frame_bits, frame_bits, frame_bitstream


@pytest.fixture(scope="module")
def cf():
    m = native.can_frames()
    if m is None:
        pytest.skip("no C compiler or Python headers: the bus uses the Python bit counts")
    return m


def _data(rng: random.Random, n: int) -> bytes:
    fill = rng.choice((None, 0x00, 0xFF, 0x55, 0x0F))  # long runs of equal bits are common
    return bytes(rng.randrange(256) if fill is None else fill for _ in range(n))


def test_classic_bit_counts_equal_the_python_reference(cf):
    rng = random.Random(7)
    for _ in range(20000):
        ext = rng.random() < 0.3
        aid = rng.randrange(1 << 29) if ext else rng.randrange(0x800)
        data = _data(rng, rng.randrange(9))
        msg = can.Message(arbitration_id=aid, data=data, is_extended_id=ext)
        assert cf.msg_bits(msg) == frame_bits(aid, data, ext), (hex(aid), data.hex(), ext)
    zero = can.Message(arbitration_id=0, data=b"\0" * 8, is_extended_id=False)
    assert cf.msg_bits(zero) == len(frame_bitstream(0, b"\0" * 8)) == 127


def test_fd_bit_counts_equal_the_python_reference(cf):
    rng = random.Random(11)
    for _ in range(5000):
        ext, brs = rng.random() < 0.3, rng.random() < 0.8
        aid = rng.randrange(1 << 29) if ext else rng.randrange(0x800)
        data = _data(rng, rng.choice(FD_SIZES))
        msg = can.Message(
            arbitration_id=aid, data=data, is_extended_id=ext, is_fd=True, bitrate_switch=brs
        )
        want = fd_bits(aid, data, ext, brs)
        assert cf.msg_bits(msg) == want == fd_frame_bits(aid, data, ext, brs), (hex(aid), data)


def test_push_appends_what_the_python_send_does_and_declines_the_rest(cf):
    msgs, key = [], []
    ok = can.Message(arbitration_id=0x181, data=bytes(range(8)), is_extended_id=False)
    assert cf.push(ok, msgs, key, 400, False) is True
    assert msgs == [ok] and key == [400, 0x181 << 21, frame_bits(0x181, bytes(range(8)))]
    ext = can.Message(arbitration_id=0x1234567, data=b"\1\2", is_extended_id=True)
    assert cf.push(ext, msgs, key, 0, False) is True
    assert key[3:] == [
        0,
        (0x48 << 21) | (3 << 19) | (0x34567 << 1),
        frame_bits(0x1234567, b"\1\2", True),
    ]
    fd = can.Message(arbitration_id=0x10, data=bytes(12), is_fd=True, is_extended_id=False)
    declined = [
        can.Message(arbitration_id=0x800, data=b"", is_extended_id=False),  # id too big
        can.Message(arbitration_id=0x10, is_remote_frame=True, is_extended_id=False),
        can.Message(arbitration_id=0x10, is_error_frame=True, is_extended_id=False),
        can.Message(arbitration_id=0x10, data=bytes(12), is_extended_id=False),  # 12 classic
        can.Message(arbitration_id=0x10, data=bytes(13), is_fd=True, is_extended_id=False),
    ]
    n = len(key)
    for m in declined:
        assert cf.push(m, msgs, key, 0, True) is False
        assert cf.msg_bits(m) is None
    assert cf.push(fd, msgs, key, 0, False) is False  # CAN FD on a classic bus
    assert len(key) == n and len(msgs) == 2
    assert cf.push(fd, msgs, key, 0, True) is True and key[-1] == fd_bits(
        0x10, bytes(12), False, False
    )


@pytest.mark.parametrize("fidelity", ["fast", "exact"])
@pytest.mark.parametrize("fd", [False, True])
def test_the_bus_delivers_the_same_with_and_without_c(monkeypatch, cf, fidelity, fd):
    def run(use_c: bool):
        monkeypatch.setattr(native, "_MODULES", {} if use_c else {"can_frames": None})
        bus = CanBus(fidelity=fidelity, data_bitrate_bps=5_000_000 if fd else None)
        assert (bus._msg_bits is not None) == use_c
        rng = random.Random(3)
        got = []
        for k in range(500):
            t = k * 1_000_000
            bus.send(can.Message(arbitration_id=0x80, data=b"", is_extended_id=False), t)
            for aid in (0x181, 0x182, 0x201, 0x202):
                n = rng.choice((8, 12, 16)) if fd else 8
                data = bytes(rng.randrange(256) for _ in range(n))
                msg = can.Message(arbitration_id=aid, data=data, is_extended_id=False)
                (bus.send_fd if fd else bus.send)(msg, t + 100_000 * (aid & 1))
                assert msg.is_fd == msg.bitrate_switch == fd
            got += [(m.arbitration_id, bytes(m.data)) for m in bus.advance(t + 999_999)]
            got += bus.delivered_ns
        return got, bus.bits_transmitted, bus.message_stats()

    with_c = run(True)
    assert with_c == run(False)


@pytest.mark.parametrize("listener", [False, True])
def test_cache_hits_replayed_in_c_equal_the_python_replay(monkeypatch, cf, listener):
    """`replay` (can_frames.c) against the Python hit path of CanBus._advance_fast: a traffic
    that repeats (hits), with frames delivered out of send order, deadline misses of a
    counted id, channels set and unset, and a pattern cache too small for all patterns."""

    def run(use_c: bool):
        bus = CanBus(
            fidelity="fast",
            pattern_cache_size=3,
            deadlines_ns={0x202: 150_000, 0x181: 400_000},
            counted_ids=frozenset({0x202}),
        )
        if not use_c:
            monkeypatch.setattr(bus, "_replay", None)
            monkeypatch.setattr(bus, "_apply", None)
        seen = []
        if listener:
            bus.listeners.append(lambda out: seen.append([m.arbitration_id for m in out]))
        rng = random.Random(5)
        got = []
        for k in range(400):
            t = k * 1_000_000
            variant = rng.randrange(5)  # 5 patterns for 3 cache places
            for aid in (0x202, 0x181, 0x80, 0x201)[: 2 + variant % 3]:
                msg = can.Message(arbitration_id=aid, data=bytes([variant] * 8))
                if aid == 0x201:
                    msg.channel = "elsewhere"
                bus.send(msg, t + 20_000 * (aid & 3))
            out = bus.advance(t + 999_999)
            got.append([(m.arbitration_id, m.timestamp, m.channel) for m in out])
            got.append(list(bus.delivered_ns))
            if k % 50 == 49:
                s = bus.take_stats()
                got.append((s.load, s.frames, s.max_latency_ns))
        counts = (bus.frames_delivered, bus.bits_transmitted, bus.deadline_misses)
        return got, seen, counts, bus.counted_misses, bus.cache_misses, bus.message_stats()

    with_c = run(True)
    assert with_c == run(False)
    assert with_c[4] < 400 - 100  # mostly hits: the replay ran


def test_pattern_statistics_in_c_equal_the_python_statements(monkeypatch, cf):
    """`pattern_stats` (can_frames.c) against _Pattern's Python statements: random batches
    with repeated ids, out-of-order deliveries, deadlines (met, missed, none) and counted ids;
    frames not of message()'s class take the Python path."""
    from cosim import can_bus

    cf.message(can.Message, 0.0, 1, False, bytearray(8))  # learns the Message class's slots
    rng = random.Random(11)
    cases = 0
    for _ in range(300):
        n = rng.randrange(1, 9)
        ids = [rng.choice((0x80, 0x181, 0x182, 0x201, 0x1FFFFFFF)) for _ in range(n)]
        msgs = [can.Message(arbitration_id=a, data=bytes(8)) for a in ids]
        key = tuple(x for _ in range(n) for x in (rng.randrange(0, 500_000), 0, 100))
        order = tuple(rng.sample(range(n), n))
        ends = tuple(sorted(rng.randrange(500_000, 2_000_000) for _ in range(n)))
        deadlines = {a: rng.randrange(100_000, 1_500_000) for a in set(ids) if rng.random() < 0.7}
        counted = frozenset(a for a in set(ids) if rng.random() < 0.5)
        got = can_bus._Pattern(key, msgs, order, ends, 0, 0, deadlines, counted)
        monkeypatch.setattr(can_bus, "_pattern_stats", None)
        want = can_bus._Pattern(key, msgs, order, ends, 0, 0, deadlines, counted)
        monkeypatch.undo()
        for name in can_bus._Pattern.__slots__:
            assert getattr(got, name) == getattr(want, name), name
        cases += got.misses > 0
    assert cases > 50  # deadline misses were part of it
    assert cf.pattern_stats(key, msgs, order, ends, deadlines, counted) is not None

    class Frame(can.Message):  # another class: the C declines, the Python statements run
        __slots__ = ()

    msgs = [Frame(arbitration_id=a, data=bytes(8)) for a in ids]
    assert cf.pattern_stats(key, msgs, order, ends, deadlines, counted) is None
