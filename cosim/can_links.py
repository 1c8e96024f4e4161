"""The per-bus side of the master (cosim/master.py): one *link* per CAN bus -- its fault
injector, its drives, its router, its late-command count and ``bus`` topic values -- in the
drive protocol of the scenario (``NativeLink``: the device's DBC frames; ``Cia402Link``:
CANopen CiA 402 PDOs), and the main *board* that decodes the feedback for the controller and
sends its commands (``NativeBoard``, ``Cia402Board``, ``LsBusBoard`` for a controller that
talks CAN itself).  The master's step calls ``link.begin_step`` (steps 1-2), ``link.advance``
(steps 3 and 5) and the board; the protocol details stay here.  `fast_exchange` gives the
master both in two C calls per step where nothing but the nodes observes the frames.
"""

from __future__ import annotations

import functools
import os

import can

from cosim import can_nodes
from cosim.can_bus import CanBus
from cosim.can_faults import FaultInjector
from cosim.can_nodes import NEVER_NS, CanRouter, ControllerNode, DriveNode
from cosim.cia402 import CanopenExchange


class Probe:
    """Values computed by the master itself (bus statistics), exposed like outputs."""

    def __init__(self, names: tuple[str, ...]):
        self.names = names
        self.y = [0.0] * len(names)


class BusLink:
    """One CAN bus of the run and what the master keeps per bus: its fault injector (the
    scenario's rules for this bus), the drives on it (joint indices), its router, the late
    commands seen on it and its ``bus`` topic values.  ``send`` goes through the injector and,
    on a CAN FD bus, sends the frame as CAN FD with bit-rate switch.

    The drive protocol (``can.profile``) is a subclass: `NativeLink` (DBC frames) or
    `Cia402Link` (CANopen CiA 402).  Per step the master calls ``begin_step`` (step 2: SYNC
    and the drives' feedback at t) and ``advance`` (steps 3 and 5: run the bus, hand the
    frames to the nodes, count late commands; returns the delivered frames)."""

    # load and frames per recording period; the counts cumulative (deadline misses: the bus's)
    PROBE = ("load", "frames", "late_commands", "timeouts", "deadline_misses")
    node_events: tuple[list, ...] = ()  # event lists the protocol's nodes append to

    def __init__(self, name, bus, faults, rule_index, drives, cmd_ids, fd: bool):
        self.name = name
        self.bus: CanBus = bus
        self.faults: FaultInjector | None = faults
        self.rule_index: tuple[int, ...] = rule_index  # injector rule -> can.faults index
        self.drives: tuple[int, ...] = drives
        self.router: CanRouter | None = None  # set by the protocol
        self.cmd_ids: frozenset[int] = cmd_ids
        self._late = 0  # commands that missed their step boundary (see late_commands)
        self.probe = Probe(self.PROBE)
        self._index = (0, 0, 0, 0)  # mechanics q, qd / electrical tau, winding temp offsets
        send = bus.send_fd if fd else bus.send
        if faults is not None:

            def send(msg, t_ns: int, on_send=faults.on_send, bus_send=bus.send) -> None:
                if fd:  # the injector sees the frame as it goes on the wire (FD flags set)
                    msg.is_fd = msg.bitrate_switch = True
                ready = on_send(msg, t_ns)
                if ready is not None:
                    bus_send(msg, ready)

        self.send = send

    @property
    def late_commands(self) -> int:
        """Commands delivered after the instant they were due (protocol-specific)."""
        return self._late

    def wire(self, m_q: int, m_qd: int, e_tau: int, e_tw: int) -> None:
        """Offsets of the drives' measured values in the mechanics / electrical outputs."""
        self._index = (m_q, m_qd, e_tau, e_tw)

    def _babble(self, t_ns: int, h_ns: int) -> None:
        faults = self.faults
        if faults is not None and faults._babble:  # babbling node(s) this step
            for f, t_f in faults.babble_frames(t_ns, h_ns):
                self.bus.send(f, t_f)

    def summary(self) -> dict:
        """Protocol-specific statistics for the run summary."""
        return {}


class NativeLink(BusLink):
    """The device's DBC protocol (cosim/can_nodes.py): at t the main board's SYNC and one
    feedback frame per drive; a command is late if it arrives after its step boundary (its
    bus deadline, `Master._native_deadlines`).  The main board's commands come from
    `NativeBoard` (one ControllerNode for all buses)."""

    def __init__(self, *base, ctrl_node, drive_nodes, extra=()):
        super().__init__(*base)
        self.ctrl_node = ctrl_node
        self._drive_nodes = tuple((i, drive_nodes[i]) for i in self.drives)
        self._c_step: bool | None = None  # begin_step in C (set at the first step)
        self._c_advance: bool | None = None  # advance's cache hits in C (the first advance)
        self.router = CanRouter(
            [ctrl_node, *(d for _, d in self._drive_nodes), *extra], broadcast=(ctrl_node.sync_id,)
        )

    def arm_drives(self, t_ns: int) -> None:
        """Start the drives' command watchdogs at t_ns (DriveNode.arm)."""
        for _, d in self._drive_nodes:
            d.arm(t_ns)

    def begin_step(self, t_ns: int, h_ns: int, mech_y, elec_y) -> None:
        self._babble(t_ns, h_ns)
        if self._c_step is None:  # decided at the first step (instrumented nodes: Python)
            nodes = (self.ctrl_node, *(d for _, d in self._drive_nodes))
            plain = all(
                "sync_frame" not in vars(n) and "feedback_frame" not in vars(n) for n in nodes
            )
            self._c_step = can_nodes._c_nodes is not None and plain
        if self._c_step:  # the statements below in C (can_frames.c feedback_step)
            can_nodes._c_nodes.feedback_step(
                can.Message, self.send, self.ctrl_node, self._drive_nodes, self._index,
                mech_y, elec_y, t_ns,
            )  # fmt: skip
            return
        send = self.send
        send(self.ctrl_node.sync_frame(t_ns), t_ns)
        iq, iqd, itau, itw = self._index
        for i, d in self._drive_nodes:
            frame = d.feedback_frame(
                mech_y[iq + i], mech_y[iqd + i], elec_y[itau + i], elec_y[itw + i], t_ns
            )
            send(frame, t_ns)

    @property
    def late_commands(self) -> int:
        """Commands delivered after their step boundary: the deadline misses of the command
        ids (their latency, however many steps late; the bus counts them: its counted ids)."""
        bus = self.bus
        if bus._counted == self.cmd_ids:
            return bus.counted_misses
        misses = bus.deadline_misses_by_id
        return sum(misses.get(c, 0) for c in self.cmd_ids)

    def advance(self, t_ns: int, count_late: bool) -> list:
        bus, router = self.bus, self.router
        if self._c_advance is None:  # decided at the first advance (instrumented: Python)
            self._c_advance = (
                bus._replay is not None
                and can_nodes._route is not None
                and can_nodes._c_nodes is not None
                and bus.advance == bus._advance_fast
                and "deliver" not in vars(router)
            )
        if self._c_advance:  # a cache hit and its routing in C (can_frames.c advance_route)
            r = can_nodes._c_nodes.advance_route(
                bus, t_ns, router._single, router._dispatch, router._broadcast
            )
            if r is not None:
                frames, nb, nu = r
                router.broadcast += nb
                router.unrouted += nu
                return frames
            frames = bus._advance_fast_py(t_ns)  # not a hit: the rest of bus.advance
        else:
            frames = bus.advance(t_ns)
        if frames:
            router.deliver(frames, bus.delivered_ns)
        return frames


class Cia402Link(BusLink):
    """CANopen CiA 402 (cosim/cia402.py): this bus's CANopen master (a CAN channel of the main
    board) and its drives in a `CanopenExchange`.  At t the drives sample and the master
    sends the SYNC; the drives answer it with their TPDOs.  An RPDO is applied at the next
    SYNC, so a late command is an RPDO delivered after that SYNC (in the next step's delivery
    after the SYNC, or one of an earlier step arriving in this step's)."""

    def __init__(self, *base, master, drive_nodes):
        super().__init__(*base)
        self.master = master
        self._drive_nodes = tuple((i, drive_nodes[i]) for i in self.drives)
        nodes = [d for _, d in self._drive_nodes]
        self.ex = CanopenExchange(self.bus, [master, *nodes], send_fn=self.send)
        self.router = self.ex.router
        self.node_events = (master.events, *(d.events for d in nodes))
        self._sync_id = master.sync_cob_id
        self._sent: list = []  # this step's RPDOs
        self._t_step_ns = 0
        # TPDO COB-ID -> start of the cycle whose TPDO last arrived (NEVER_NS: none yet)
        self._tpdo_cycle = dict.fromkeys(master.tpdo_ids, NEVER_NS)
        self.stale_feedback = 0  # TPDOs of an earlier cycle still in use at the sample

    def begin_step(self, t_ns: int, h_ns: int, mech_y, elec_y) -> None:
        self._babble(t_ns, h_ns)
        self._t_step_ns = t_ns
        iq, iqd, itau, itw = self._index
        for i, d in self._drive_nodes:
            d.sample(mech_y[iq + i], mech_y[iqd + i], elec_y[itau + i], elec_y[itw + i], t_ns)
        self.ex.send(self.master.sync_frame(t_ns), t_ns)

    def advance(self, t_ns: int, count_late: bool) -> list:
        frames = self.ex.advance(t_ns)
        cmd_ids = self.cmd_ids
        if count_late:  # up to the sample instant: RPDOs after the SYNC missed it
            after_sync = False
            t0 = self._t_step_ns
            tpdo = self._tpdo_cycle
            for f in frames:
                aid = f.arbitration_id
                if aid == self._sync_id:
                    after_sync = True
                elif after_sync:
                    if aid in cmd_ids:
                        self._late += 1
                    elif aid in tpdo:  # this cycle's reply to the SYNC
                        tpdo[aid] = t0
            for cycle in tpdo.values():  # a drive's TPDO from an earlier cycle (or lost)
                if NEVER_NS < cycle < t0:
                    self.stale_feedback += 1
        else:  # to the step edge: this step's RPDOs are on time, earlier ones are not
            sent = self._sent
            tpdo = self._tpdo_cycle
            for f in frames:
                aid = f.arbitration_id
                if aid in cmd_ids:
                    if not any(f is m for m in sent):
                        self._late += 1
                elif aid in tpdo:  # this cycle's, but after the sample: used next cycle
                    tpdo[aid] = self._t_step_ns
        return frames

    def send_commands(self, cmd, enable: bool, t_ns: int) -> None:
        frames = self.master.command_frames([cmd[i] for i in self.drives], enable, t_ns)
        self._sent = frames
        send = self.ex.send
        for f in frames:
            send(f, t_ns)

    def summary(self) -> dict:
        m = self.master
        return {
            "canopen": {
                "stale_feedback_samples": self.stale_feedback,
                "late_replies": self.ex.late_replies,
                "emcy": [
                    {"t_s": t / 1e9, "node": m.node_ids[i], "code": code, "register": reg}
                    for t, i, code, reg in m.emcy
                ],
                "drives": {
                    d.name: {
                        "state": d.state.name,
                        "nmt": d.nmt_state.name if d.nmt_state is not None else None,
                        "syncs": d.syncs,
                        "commands_received": d.commands_received,
                        "emcy_sent": d.emcy_sent,
                        "rx_errors": d.rx_errors,
                    }
                    for _, d in self._drive_nodes
                },
                "rpdo_saturations": m.saturation_count,
            }
        }


class NativeBoard:
    """The main board on the DBC protocol: one ControllerNode on every bus; its commands (one
    frame per drive) go to each drive's bus.  ``feedback``: (q, qd, tau_meas lists, index)
    per joint, as decoded from the bus."""

    def __init__(self, node, links: list[BusLink], n: int):
        self.node = node
        self.links = links
        self._link_of_drive = [next(x for x in links if i in x.drives) for i in range(n)]
        self.feedback = [(node.q, node.qd, node.tau_meas, i) for i in range(n)]
        self._c_sends: tuple | None = None  # the sends of send_commands in C (first step)

    def start(self, t_ns: int) -> None:
        for link in self.links:  # the drives power on with the board
            link.arm_drives(t_ns)

    def send_commands(self, cmd, enable: bool, t_ns: int) -> None:
        node = self.node
        if self._c_sends is None:  # decided at the first step (instrumented node: Python)
            plain = can_nodes._c_nodes is not None and "command_frames" not in vars(node)
            self._c_sends = tuple(link.send for link in self._link_of_drive) if plain else ()
        if self._c_sends and len(cmd) == node.n_drives:  # the statements below in C
            can_nodes._c_nodes.commands_step(can.Message, node, cmd, enable, t_ns, self._c_sends)
            return
        commands = node.command_frames(cmd, enable, t_ns)
        for f, link in zip(commands, self._link_of_drive, strict=True):  # each on its bus
            link.send(f, t_ns)

    def feedback_age_ns(self, i: int, t_ns: int) -> int:
        return self.node.feedback_age_ns(i, t_ns)


class LsBusBoard:
    """An FMI-LS-BUS controller (cosim/ls_bus_controller.py) is its own main board: it
    decodes the feedback itself (``feedback`` is empty: the master writes no inputs) and its
    command frames go out at the sample instant, each on its drive's bus (by the DBC's
    DriveCommand ids; other frames on the first bus).  Its own CAN fault confinement replaces
    the master's feedback watchdog (``feedback_age_ns`` 0)."""

    def __init__(self, ctrl, links: list[BusLink], db):
        self.ctrl = ctrl
        self.feedback = []
        self._link_of = {}
        for link in links:
            for i in link.drives:
                self._link_of[db.get_message_by_name(f"DriveCommand_{i + 1}").frame_id] = link
        self._default = links[0]
        self.links = links

    def start(self, t_ns: int) -> None:
        for link in self.links:  # the drives power on with the board
            link.arm_drives(t_ns)

    def send_commands(self, cmd, enable: bool, t_ns: int) -> None:
        for f in self.ctrl.tx_frames:
            self._link_of.get(f.arbitration_id, self._default).send(f, t_ns)

    def feedback_age_ns(self, i: int, t_ns: int) -> int:
        return 0


class Cia402Board:
    """The main board as CANopen master: one `Cia402Master` per bus (its CAN channel), the
    drives powered on with the board at the start of the run."""

    def __init__(self, links: list[Cia402Link], drive_nodes, n: int):
        self.links = links
        self.drive_nodes = drive_nodes
        src = [None] * n
        for link in links:
            for j, i in enumerate(link.drives):
                src[i] = (link.master, j)
        self._src = src
        self.feedback = [(m.q, m.qd, m.tau_meas, j) for m, j in src]

    def start(self, t_ns: int) -> None:
        for d in self.drive_nodes:
            d.power_on(t_ns)

    def send_commands(self, cmd, enable: bool, t_ns: int) -> None:
        for link in self.links:
            link.send_commands(cmd, enable, t_ns)

    def feedback_age_ns(self, i: int, t_ns: int) -> int:
        # the board powers up with the drives: the first TPDO comes after NMT start and the
        # first SYNC in Operational (~1 ms), so the watchdog counts from t = 0, not "never"
        m, j = self._src[i]
        return t_ns - max(m.last_feedback_ns[j], 0)


def fast_exchange(links: list[BusLink], board, quiet: bool):
    """The C twin of a step's CAN exchange (can_frames.c ``Exchange``), or None.

    ``feedback(t_ns, t_limit, mech_y, elec_y)`` is the link's ``begin_step`` and its advance
    to ``t_limit``, ``commands(cmd, enable, t_ns, t_limit)`` the board's ``send_commands`` and
    the advance, each without python-can Messages when the bus replays a cached pattern;
    False (nothing done) when not, and the caller runs the Python path.  Only where the
    frames are observed by nothing but the nodes and the bus counts: the DBC protocol on one
    classic fast-mode bus (``quiet``: no CAN log or /can topic; no fault injector, no custom
    timing, no listeners -- checked at every call), the plain nodes with their C per-frame
    methods, routed one receiver per id.  ``EXOCOSIM_PYTHON_CAN_EXCHANGE=1`` keeps the
    Python path (the reference; the results are bit-identical, tests/cosim/test_can_modes.py).
    """
    cf = can_nodes._c_nodes
    if cf is None or not quiet or os.environ.get("EXOCOSIM_PYTHON_CAN_EXCHANGE"):
        return None
    if len(links) != 1 or type(board) is not NativeBoard or type(links[0]) is not NativeLink:
        return None
    link, ctrl = links[0], board.node
    bus, router = link.bus, link.router
    nodes = (ctrl, *(d for _, d in link._drive_nodes))
    if (
        link.faults is not None
        or link.send is not bus.send  # CAN FD, or an injector
        or bus._replay is None  # the fast mode with the default timing (CanBus.__init__)
        or bus.advance != bus._advance_fast  # and no corrupt hook
        or type(ctrl) is not ControllerNode
        or any(type(d) is not DriveNode for d in nodes[1:])
        or type(router) is not CanRouter
        or "deliver" in vars(router)
        or any(
            f in vars(n) for n in nodes for f in ("sync_frame", "feedback_frame", "command_frames")
        )
        or ctrl._sync_ext
        or ctrl.sync_id in router._dispatch
        or ctrl.sync_id not in router._broadcast
    ):
        return None

    def codec(fc):  # the C Codec behind a FrameCodec, or None
        c = getattr(fc.encode, "__self__", None)
        return c if type(c) is cf.Codec and not fc.is_extended else None

    def receiver(fid: int, func):  # the one node the router hands frame fid to, by func
        h = router._single.get(fid)
        ok = type(h) is functools.partial and h.func is func and len(h.args) == 1
        return h.args[0] if ok and not h.keywords else None

    feeds = []
    for i, d in link._drive_nodes:
        fid = d._fb.frame_id
        slot = ctrl._fb_slots.get(fid)
        if slot is None or receiver(fid, cf.ctrl_feedback_in) is not ctrl:
            return None
        ci, cfc, cv, cix = slot
        feeds.append((i, d, codec(d._fb), d._fb_values, d._fb_idx, fid, ci, codec(cfc), cv, cix))
    cmds = []
    for fc, v, idx in ctrl._cmd_slots:
        d = receiver(fc.frame_id, cf.drive_command_in)
        if d not in nodes[1:] or d._cmd.frame_id != fc.frame_id:
            return None
        cmds.append((codec(fc), v, idx, fc.frame_id, d, codec(d._cmd), d._cmd_values))
    if any(e[2] is None or e[7] is None for e in feeds) or any(
        e[0] is None or e[5] is None for e in cmds
    ):
        return None
    try:
        return cf.Exchange(bus, router, ctrl, ctrl.sync_id, link._index, tuple(feeds), tuple(cmds))
    except (TypeError, ValueError):  # a layout it does not take (e.g. an extended SYNC id)
        return None
