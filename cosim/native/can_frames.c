/*
 * _can_frames: exact bit counts of CAN frames for the bus's hot paths, a CPython extension
 * (one call per frame costs ~0.1 us, against ~1 us for the table-driven Python).  The C twin
 * of cosim/can_bus.py -- same bit sequences, same numbers (tests/cosim/test_can_native.py):
 *
 * classic (frame_bits / frame_bitstream, ISO 11898-1 / Bosch CAN 2.0 A/B): SOF, arbitration
 *   and control fields (standard: id(11), RTR, IDE, r0; extended: base(11), SRR, IDE,
 *   ext(18), RTR, r1, r0), DLC(4), data MSB first, CRC-15 (poly 0x4599) over the unstuffed
 *   bits; a complementary stuff bit after every 5 equal bits SOF..CRC (a stuff bit starts a
 *   new run); then 13 recessive bits (CRC delimiter, ACK, ACK delimiter, EOF(7), IFS(3)).
 * CAN FD (fd_frame_bits, ISO 11898-1:2015): SOF, identifier (standard: id(11), RRS, IDE;
 *   extended: base(11), SRR, IDE, ext(18), RRS), FDF, res, BRS, ESI, DLC(4), data, dynamically
 *   stuffed (no dynamic stuff bit after the last data bit: the fixed one replaces it); stuff
 *   count + CRC with fixed stuff bits: 27 bits up to 16 data bytes, else 32; 13 trailer bits.
 *   Result (bits at the nominal rate, bits at the data rate from ESI to the CRC's end), or
 *   (all bits, 0) without BRS.
 *
 * Functions (frames the bus has already checked, or -- push -- checks here and declines):
 *   msg_bits(msg) -> int (classic) | (nominal, data) (CAN FD) | None (remote, error frame or
 *       an id / length that does not fit: the caller's Python path raises the error)
 *   push(msg, msgs, key, t_off, fd_ok) -> bool: the fast mode's send of a valid data frame
 *       (CAN FD only when fd_ok): appends msg to msgs and (t_off, arbitration key, bits) to
 *       key, as cosim/can_bus.py CanBus._send_fast does; False (nothing appended) otherwise.
 *   Batch(msgs, key, fallback, fd_ok): ``push`` bound to the bus's batch lists with the bus
 *       time ``now`` (set by the bus at every advance); ``send(msg, t_ns)`` is CanBus.send
 *       in the fast mode, ``fallback(msg, t_ns)`` for all it declines; ``send_fd`` marks the
 *       frame CAN FD with bit-rate switch first (CanBus.send_fd).
 *   Codec(...): FrameCodec's encode / decode (cosim/can_nodes.py), see below.
 *   route(single, dispatch, broadcast, frames, delivery_ns): CanRouter.deliver's loop.
 *   Exchange(...): a step's DBC exchange on a quiet fast bus without Message objects (the
 *       nodes' sends, the cached pattern's replay and the routing in two calls), see below.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>
#include "slots.h"
#include <stdint.h>
#include <string.h>

#define CRC15_POLY 0x4599u
#define TRAILER_BITS 13

static PyObject *s_id, *s_data, *s_ext, *s_rtr, *s_err, *s_fd, *s_brs;
static const int FD_DLC[65] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  -1, -1, -1, 9,  -1, -1, -1, 10, -1, -1, -1, 11, -1,
    -1, -1, 12, -1, -1, -1, -1, -1, -1, -1, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
    -1, -1, -1, -1, 14, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 15};

/* Stuffing state after a bit: (last bit, run length 1..4) as last << 2 | (run - 1), as in
 * cosim/can_bus.py _stuff_step.  ST8[state][byte], ST7[state][7 bits] = new state << 4 | stuff
 * bits inserted while sending the chunk MSB first (at most 3); CRC8[b]: CRC-15 of byte b from
 * a zero register (the register update per byte is then crc << 8 ^ CRC8[crc >> 7 ^ b]). */
static unsigned char ST8[8][256], ST7[8][128];
static unsigned CRC8[256];

static int step_bit(int *state, int bit)
{
    const int last = *state >> 2, run = (*state & 3) + 1;
    if (bit != last) {
        *state = bit << 2;
        return 0;
    }
    if (run + 1 == 5) { /* the complementary stuff bit starts a new run of length 1 */
        *state = (!bit) << 2;
        return 1;
    }
    *state = (last << 2) | run;
    return 0;
}

static void init_tables(void)
{
    for (int st = 0; st < 8; st++)
        for (int b = 0; b < 256; b++) {
            int s = st, n = 0;
            for (int k = 7; k >= 0; k--) n += step_bit(&s, (b >> k) & 1);
            ST8[st][b] = (unsigned char)((s << 4) | n);
            if (b < 128) {
                s = st, n = 0;
                for (int k = 6; k >= 0; k--) n += step_bit(&s, (b >> k) & 1);
                ST7[st][b] = (unsigned char)((s << 4) | n);
            }
        }
    for (unsigned b = 0; b < 256; b++) {
        unsigned crc = b << 7;
        for (int k = 0; k < 8; k++)
            crc = ((crc & 0x4000u) ? (crc << 1) ^ CRC15_POLY : crc << 1) & 0x7FFFu;
        CRC8[b] = crc;
    }
}

/* The header -- SOF through DLC -- of one (id, format, length) is the same in every frame, so
 * its CRC register, stuffing state and bits are computed once and kept (a direct-mapped
 * cache); the data bytes and the CRC then go through the tables. */
typedef struct {
    uint64_t key; /* id << 10 | len << 3 | ext << 2 | fd << 1 | brs, + 1 (0: empty) */
    unsigned crc; /* classic: the CRC-15 register after the header */
    int state;    /* stuffing state after the header's last bit */
    long bits;    /* header bits incl. stuff bits (CAN FD without data: nominal bits) */
    long n_arb;   /* CAN FD: bits through BRS (without data: data-phase bits) */
} Head;

#define HEAD_CACHE 4096
static Head heads[HEAD_CACHE];

/* the header as one value of hl bits, SOF the most significant */
static uint64_t header_value(unsigned long id, int ext, int fd, int brs, Py_ssize_t len, int *hl,
                             int *arb_end)
{
    uint64_t h = 0; /* SOF = 0 */
    int n = 1;
#define PUT(v, w) (h = (h << (w)) | (uint64_t)(v), n += (w))
    if (ext) {
        PUT(id >> 18, 11);
        PUT(3, 2); /* SRR, IDE */
        PUT(id & 0x3FFFFu, 18);
        PUT(0, fd ? 1 : 3); /* FD: RRS; classic: RTR, r1, r0 */
    } else {
        PUT(id, 11);
        PUT(0, fd ? 2 : 3); /* FD: RRS, IDE; classic: RTR, IDE, r0 */
    }
    if (fd) {
        PUT(4u | (unsigned)brs, 3); /* FDF = 1, res = 0, BRS */
        *arb_end = n - 1;           /* the BRS bit: the arbitration phase ends here */
        PUT(0, 1);                  /* ESI */
        PUT(FD_DLC[len], 4);
    } else {
        PUT(len, 4);
        *arb_end = -1;
    }
#undef PUT
    *hl = n;
    return h;
}

static long fd_data_phase(long out, long n_arb, Py_ssize_t len)
{
    return out - n_arb + (len <= 16 ? 4 + 17 + 6 : 4 + 21 + 7);
}

static const Head *head_of(unsigned long id, int ext, int fd, int brs, Py_ssize_t len)
{
    const uint64_t key = (((uint64_t)id << 10) | ((uint64_t)len << 3) | (ext << 2) | (fd << 1) | brs) + 1;
    Head *e = &heads[(key * 0x9E3779B97F4A7C15ull) >> 52];
    int hl, arb_end, state = 0, k;
    long out = 1, n_arb = 0;
    unsigned crc = 0;
    uint64_t h;
    if (e->key == key) return e;
    h = header_value(id, ext, fd, brs, len, &hl, &arb_end);
    for (k = 0; k < hl; k++) {
        const int bit = (int)((h >> (hl - 1 - k)) & 1u);
        const unsigned fb = (unsigned)bit ^ ((crc >> 14) & 1u);
        crc = ((crc << 1) & 0x7FFFu) ^ (CRC15_POLY & (0u - fb));
        if (k == 0) continue; /* SOF: state 0 (last bit 0, run 1) */
        out++;
        if (k == arb_end) n_arb = out; /* a stuff bit after BRS is at the data rate */
        if (fd && len == 0 && k == hl - 1) break; /* the fixed stuff bit replaces it */
        out += step_bit(&state, bit);
    }
    e->key = key;
    e->crc = crc;
    e->state = state;
    e->bits = out;
    e->n_arb = n_arb;
    if (fd && len == 0) { /* final: (nominal, data phase) */
        e->bits = n_arb + TRAILER_BITS;
        e->n_arb = fd_data_phase(out, n_arb, 0);
        if (!brs) {
            e->bits += e->n_arb;
            e->n_arb = 0;
        }
    }
    return e;
}

static long classic_bits(unsigned long id, int ext, const unsigned char *d, Py_ssize_t len)
{
    const Head *e = head_of(id, ext, 0, 0, len);
    unsigned crc = e->crc;
    int state = e->state, v;
    long n = e->bits + 8 * len + 15 + TRAILER_BITS;
    for (Py_ssize_t i = 0; i < len; i++) {
        crc = ((crc << 8) & 0x7FFFu) ^ CRC8[((crc >> 7) ^ d[i]) & 0xFFu];
        v = ST8[state][d[i]];
        state = v >> 4;
        n += v & 15;
    }
    v = ST7[state][crc >> 8]; /* the CRC, most significant bit first: 7 + 8 bits */
    n += v & 15;
    return n + (ST8[v >> 4][crc & 0xFFu] & 15);
}

static void fd_frame_bits(unsigned long id, int ext, int brs, const unsigned char *d,
                          Py_ssize_t len, long *nominal, long *data_phase)
{
    const Head *e = head_of(id, ext, 1, brs, len);
    long out = e->bits + 8 * len, dp;
    int state = e->state, v;
    if (len == 0) {
        *nominal = e->bits;
        *data_phase = e->n_arb;
        return;
    }
    for (Py_ssize_t i = 0; i + 1 < len; i++) {
        v = ST8[state][d[i]];
        state = v >> 4;
        out += v & 15;
    }
    /* no dynamic stuff bit after the last data bit: the fixed stuff bit replaces it */
    out += ST7[state][d[len - 1] >> 1] & 15;
    dp = fd_data_phase(out, e->n_arb, len);
    if (brs) {
        *nominal = e->n_arb + TRAILER_BITS;
        *data_phase = dp;
    } else {
        *nominal = e->n_arb + TRAILER_BITS + dp;
        *data_phase = 0;
    }
}

typedef struct {
    unsigned long id;
    int ext, fd, brs;
    Py_buffer view;
} Frame;

/* The Message attributes by slot offset: python-can's Message has __slots__, so reading the
 * slot directly saves the generic attribute lookup (most of a call's cost).  Cached for one
 * type, checked at every call; another type (or no member slots) takes PyObject_GetAttr. */
enum { A_RTR, A_ERR, A_FD, A_EXT, A_BRS, A_ID, A_DATA, N_ATTR };
static PyObject **attr_names[N_ATTR] = {&s_rtr, &s_err, &s_fd, &s_ext, &s_brs, &s_id, &s_data};
static PyTypeObject *slot_type;
static Py_ssize_t slot_off[N_ATTR];

static void learn_slots(PyTypeObject *tp)
{
    Py_ssize_t off[N_ATTR];
    for (int i = 0; i < N_ATTR; i++) {
        PyObject *d = _PyType_Lookup(tp, *attr_names[i]); /* borrowed */
        if (d == NULL || !Py_IS_TYPE(d, &PyMemberDescr_Type)) return;
        PyMemberDef *m = ((PyMemberDescrObject *)d)->d_member;
        if (m->type != T_OBJECT_EX) return;
        off[i] = m->offset;
    }
    memcpy(slot_off, off, sizeof off);
    slot_type = tp; /* types are long-lived; a stale pointer only means a cache miss */
}

/* new reference to msg.<attr i>, or NULL with an exception set */
static PyObject *get(PyObject *msg, int i)
{
    if (Py_TYPE(msg) == slot_type) {
        PyObject *v = *(PyObject **)((char *)msg + slot_off[i]);
        if (v != NULL) {
            Py_INCREF(v);
            return v;
        }
    }
    return PyObject_GetAttr(msg, *attr_names[i]);
}

static int flag(PyObject *msg, int i)
{
    PyObject *v = get(msg, i);
    int r;
    if (v == NULL) return -1;
    r = v == Py_True ? 1 : v == Py_False ? 0 : PyObject_IsTrue(v);
    Py_DECREF(v);
    return r;
}

/* 1: a data frame that fits (view held: release it), 0: not one, -1: Python error */
static int read_frame(PyObject *msg, Frame *f)
{
    PyObject *v;
    int rtr, err;
    if (Py_TYPE(msg) != slot_type) learn_slots(Py_TYPE(msg));
    if ((rtr = flag(msg, A_RTR)) < 0 || (err = flag(msg, A_ERR)) < 0) return -1;
    if (rtr || err) return 0;
    if ((f->fd = flag(msg, A_FD)) < 0 || (f->ext = flag(msg, A_EXT)) < 0) return -1;
    f->brs = 0;
    if (f->fd && (f->brs = flag(msg, A_BRS)) < 0) return -1;
    v = get(msg, A_ID);
    if (v == NULL) return -1;
    f->id = PyLong_AsUnsignedLong(v);
    Py_DECREF(v);
    if (PyErr_Occurred()) { /* negative or huge: not an identifier */
        PyErr_Clear();
        return 0;
    }
    if (f->id >= (f->ext ? (1ul << 29) : (1ul << 11))) return 0;
    v = get(msg, A_DATA);
    if (v == NULL) return -1;
    if (PyObject_GetBuffer(v, &f->view, PyBUF_SIMPLE) < 0) {
        Py_DECREF(v);
        PyErr_Clear();
        return 0;
    }
    Py_DECREF(v); /* the view keeps the buffer's owner alive */
    if (f->fd ? (f->view.len > 64 || FD_DLC[f->view.len] < 0) : f->view.len > 8) {
        PyBuffer_Release(&f->view);
        return 0;
    }
    return 1;
}

static PyObject *frame_bits_obj(Frame *f)
{
    const unsigned char *d = (const unsigned char *)f->view.buf;
    if (f->fd) {
        long nb, db;
        fd_frame_bits(f->id, f->ext, f->brs, d, f->view.len, &nb, &db);
        return Py_BuildValue("(ll)", nb, db);
    }
    return PyLong_FromLong(classic_bits(f->id, f->ext, d, f->view.len));
}

static PyObject *msg_bits(PyObject *self, PyObject *msg)
{
    Frame f;
    PyObject *r;
    const int ok = read_frame(msg, &f);
    (void)self;
    if (ok < 0) return NULL;
    if (ok == 0) Py_RETURN_NONE;
    r = frame_bits_obj(&f);
    PyBuffer_Release(&f.view);
    return r;
}

static PyObject *push(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    Frame f;
    PyObject *bits, *key, *msgs, *pattern;
    int ok, fd_ok;
    (void)self;
    if (nargs != 5 || !PyList_Check(args[1]) || !PyList_Check(args[2])) {
        PyErr_SetString(PyExc_TypeError, "push(msg, msgs: list, key: list, t_off, fd_ok)");
        return NULL;
    }
    msgs = args[1];
    pattern = args[2];
    fd_ok = PyObject_IsTrue(args[4]);
    if (fd_ok < 0) return NULL;
    ok = read_frame(args[0], &f);
    if (ok < 0) return NULL;
    if (ok == 0) Py_RETURN_FALSE;
    if (f.fd && !fd_ok) {
        PyBuffer_Release(&f.view);
        Py_RETURN_FALSE;
    }
    bits = frame_bits_obj(&f);
    PyBuffer_Release(&f.view);
    if (bits == NULL) return NULL;
    /* cosim/can_bus.py arbitration_key */
    if (f.ext)
        key = PyLong_FromUnsignedLongLong(((unsigned long long)(f.id >> 18) << 21) |
                                          (3ull << 19) | ((unsigned long long)(f.id & 0x3FFFFu) << 1));
    else
        key = PyLong_FromUnsignedLongLong((unsigned long long)f.id << 21);
    if (key == NULL || PyList_Append(pattern, args[3]) < 0 || PyList_Append(pattern, key) < 0 ||
        PyList_Append(pattern, bits) < 0 || PyList_Append(msgs, args[0]) < 0) {
        Py_XDECREF(key);
        Py_DECREF(bits);
        return NULL;
    }
    Py_DECREF(key);
    Py_DECREF(bits);
    Py_RETURN_TRUE;
}

/* Batch: the fast mode's send as one C call, on the bus's own batch lists (CanBus._send_fast
 * in C for the data frames that fit; everything else -- a frame to reject, a time before
 * ``now`` -- goes to ``fallback(msg, t_ns)``, the Python method, which raises the errors). */
typedef struct {
    PyObject_HEAD
    long long now;
    PyObject *msgs, *key, *fallback;
    int fd_ok;
} Batch;
static PyTypeObject *batch_type, *codec_type; /* set at module init */

static PyObject *batch_send(Batch *self, PyObject *const *args, Py_ssize_t nargs)
{
    long long t;
    PyObject *off, *r, *fw[2];
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "send(msg, t_ns)");
        return NULL;
    }
    t = as_ll(args[1]);
    if (t == -1 && PyErr_Occurred()) PyErr_Clear();
    else if (t >= self->now) {
        off = PyLong_FromLongLong(t - self->now);
        if (off == NULL) return NULL;
        {
            PyObject *pargs[5] = {args[0], self->msgs, self->key, off,
                                  self->fd_ok ? Py_True : Py_False};
            r = push(NULL, pargs, 5);
        }
        Py_DECREF(off);
        if (r != Py_False) {
            if (r == NULL) return NULL;
            Py_DECREF(r);
            Py_RETURN_NONE;
        }
        Py_DECREF(r);
    }
    fw[0] = args[0];
    fw[1] = args[1];
    return PyObject_Vectorcall(self->fallback, fw, 2, NULL);
}

/* send_fd(msg, t_ns): CanBus.send_fd -- mark the frame CAN FD with bit-rate switch, then send */
static PyObject *batch_send_fd(Batch *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "send_fd(msg, t_ns)");
        return NULL;
    }
    if (PyObject_SetAttr(args[0], s_fd, Py_True) < 0 ||
        PyObject_SetAttr(args[0], s_brs, Py_True) < 0)
        return NULL;
    return batch_send(self, args, nargs);
}

static int batch_traverse(Batch *self, visitproc visit, void *arg)
{
    Py_VISIT(Py_TYPE(self));
    Py_VISIT(self->msgs);
    Py_VISIT(self->key);
    Py_VISIT(self->fallback);
    return 0;
}

static int batch_clear(Batch *self)
{
    Py_CLEAR(self->msgs);
    Py_CLEAR(self->key);
    Py_CLEAR(self->fallback);
    return 0;
}

static void batch_dealloc(Batch *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    PyObject_GC_UnTrack(self);
    batch_clear(self);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

static int batch_init(Batch *self, PyObject *args, PyObject *kw)
{
    PyObject *msgs, *key, *fallback;
    int fd_ok;
    static char *names[] = {"msgs", "key", "fallback", "fd_ok", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O!O!Op", names, &PyList_Type, &msgs,
                                     &PyList_Type, &key, &fallback, &fd_ok))
        return -1;
    Py_INCREF(msgs);
    Py_INCREF(key);
    Py_INCREF(fallback);
    batch_clear(self);
    self->msgs = msgs;
    self->key = key;
    self->fallback = fallback;
    self->fd_ok = fd_ok;
    self->now = 0;
    return 0;
}

static PyMethodDef batch_methods[] = {
    {"send", (PyCFunction)(void (*)(void))batch_send, METH_FASTCALL, "CanBus.send, fast mode"},
    {"send_fd", (PyCFunction)(void (*)(void))batch_send_fd, METH_FASTCALL, "CanBus.send_fd"},
    {NULL, NULL, 0, NULL}};

static PyMemberDef batch_members[] = {
    {"now", T_LONGLONG, offsetof(Batch, now), 0, "the bus time [ns] offsets count from"},
    {NULL, 0, 0, 0, NULL}};

static PyType_Slot batch_slots[] = {
    {Py_tp_init, batch_init},       {Py_tp_dealloc, batch_dealloc},
    {Py_tp_traverse, batch_traverse}, {Py_tp_clear, batch_clear},
    {Py_tp_methods, batch_methods}, {Py_tp_members, batch_members},
    {Py_tp_new, PyType_GenericNew}, {0, NULL}};

static PyType_Spec batch_spec = {"_can_frames.Batch", sizeof(Batch), 0,
                                 Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC, batch_slots};

/* Codec: cosim/can_nodes.py FrameCodec's compiled path (little-endian integer signals with
 * linear scaling, payload <= 8 bytes) in C, with the same arithmetic -- raw = round-half-even
 * of (v - offset) / scale, masked two's complement at the start bit; decode raw * scale +
 * offset after sign extension -- so the frames and values are bit-identical (tested).
 * Codec(specs, length, saturations, names, message): specs = ((start, mask, scale, offset,
 * lo, hi, sign_bit), ...) in signal order; values outside [lo, hi] are clamped and counted in
 * saturations[i] (the caller's list); NaN raises ValueError "<message>.<signal> is NaN". */
#include <math.h>

typedef struct {
    int start;
    uint64_t mask, sign_bit;
    double scale, offset, lo, hi;
} Sig;

typedef struct {
    PyObject_HEAD
    Py_ssize_t n, length;
    Sig *sig;
    PyObject *saturations, *names, *message;
} Codec;

static void codec_dealloc(Codec *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    PyMem_Free(self->sig);
    Py_XDECREF(self->saturations);
    Py_XDECREF(self->names);
    Py_XDECREF(self->message);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

static int codec_init(Codec *self, PyObject *args, PyObject *kw)
{
    PyObject *specs, *sat, *names, *message;
    Py_ssize_t length, n;
    static char *kws[] = {"specs", "length", "saturations", "names", "message", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O!nO!O!U", kws, &PyTuple_Type, &specs, &length,
                                     &PyList_Type, &sat, &PyTuple_Type, &names, &message))
        return -1;
    n = PyTuple_GET_SIZE(specs);
    if (length < 0 || length > 8 || n > 64 || PyList_GET_SIZE(sat) != n ||
        PyTuple_GET_SIZE(names) != n) {
        PyErr_SetString(PyExc_ValueError,
                        "Codec: length 0..8, <= 64 signals, one saturation and name per spec");
        return -1;
    }
    PyMem_Free(self->sig);
    self->sig = PyMem_Calloc(n ? (size_t)n : 1, sizeof(Sig));
    if (self->sig == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        Sig *g = &self->sig[i];
        unsigned long long mask, sign;
        if (!PyArg_ParseTuple(PyTuple_GET_ITEM(specs, i), "iKddddK", &g->start, &mask, &g->scale,
                              &g->offset, &g->lo, &g->hi, &sign))
            return -1;
        g->mask = mask;
        g->sign_bit = sign;
        if (g->start < 0 || g->start >= 64 || mask == 0 || (mask & (mask + 1)) ||
            (mask << g->start) >> g->start != mask) {
            PyErr_SetString(PyExc_ValueError, "Codec: a signal does not fit 64 bits");
            return -1;
        }
    }
    self->n = n;
    self->length = length;
    Py_INCREF(sat);
    Py_INCREF(names);
    Py_INCREF(message);
    Py_XSETREF(self->saturations, sat);
    Py_XSETREF(self->names, names);
    Py_XSETREF(self->message, message);
    return 0;
}

static int count_saturation(Codec *self, Py_ssize_t i)
{
    PyObject *old = PyList_GET_ITEM(self->saturations, i), *one = PyLong_FromLong(1), *new_;
    if (one == NULL) return -1;
    new_ = PyNumber_Add(old, one);
    Py_DECREF(one);
    if (new_ == NULL) return -1;
    PyList_SET_ITEM(self->saturations, i, new_); /* steals new_; old released below */
    Py_DECREF(old);
    return 0;
}

/* The frame data of the doubles v[0..n) (the encode arithmetic above): values outside their
 * range are clamped and marked in *clamped (bit i: signal i); -1, or the index of the first
 * NaN (the data then unfinished).  No side effects: the caller counts the saturations. */
static Py_ssize_t pack(const Codec *self, const double *v, unsigned char *out, uint64_t *clamped)
{
    uint64_t x = 0;
    *clamped = 0;
    for (Py_ssize_t i = 0; i < self->n; i++) {
        const Sig *g = &self->sig[i];
        double w = v[i];
        if (!(g->lo <= w && w <= g->hi)) { /* out of range or NaN (rare) */
            if (w > g->hi) w = g->hi;
            else if (w < g->lo) w = g->lo;
            else return i;
            *clamped |= 1ull << i;
        }
        x |= ((uint64_t)(int64_t)nearbyint((w - g->offset) / g->scale) & g->mask) << g->start;
    }
    for (Py_ssize_t k = 0; k < self->length; k++) out[k] = (unsigned char)(x >> (8 * k));
    return -1;
}

/* the saturations pack marked, counted in the caller's list */
static int count_clamped(Codec *self, uint64_t clamped)
{
    for (Py_ssize_t i = 0; clamped; i++, clamped >>= 1)
        if ((clamped & 1) && count_saturation(self, i) < 0) return -1;
    return 0;
}

static PyObject *codec_encode(Codec *self, PyObject *values)
{
    unsigned char out[8];
    double v[64];
    uint64_t clamped;
    PyObject *seq = PySequence_Fast(values, "encode: values must be a sequence");
    if (seq == NULL) return NULL;
    if (PySequence_Fast_GET_SIZE(seq) < self->n) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_IndexError, "encode: fewer values than signals");
        return NULL;
    }
    for (Py_ssize_t i = 0; i < self->n; i++) {
        v[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
        if (v[i] == -1.0 && PyErr_Occurred()) {
            Py_DECREF(seq);
            return NULL;
        }
    }
    Py_DECREF(seq);
    const Py_ssize_t nan = pack(self, v, out, &clamped);
    if (count_clamped(self, clamped) < 0) return NULL; /* those before a NaN, as before */
    if (nan >= 0) {
        PyErr_Format(PyExc_ValueError, "%U.%U is NaN", self->message,
                     PyTuple_GET_ITEM(self->names, nan));
        return NULL;
    }
    return PyByteArray_FromStringAndSize((const char *)out, self->length);
}

/* the values of data d[0..len) into out (a list of at least n items): 0, or -1 with a
 * ValueError when len is not the DBC length (or another error) */
static int decode_raw(Codec *self, const unsigned char *d, Py_ssize_t len, PyObject *out)
{
    uint64_t x = 0;
    if (len != self->length) {
        PyErr_Format(PyExc_ValueError, "%U: %zd data bytes, the DBC says %zd", self->message,
                     len, self->length);
        return -1;
    }
    for (Py_ssize_t k = 0; k < len; k++) x |= (uint64_t)d[k] << (8 * k);
    for (Py_ssize_t i = 0; i < self->n; i++) {
        const Sig *g = &self->sig[i];
        uint64_t r = (x >> g->start) & g->mask;
        int64_t s = (int64_t)r;
        PyObject *f;
        if (r & g->sign_bit) s = (int64_t)r - (int64_t)(g->sign_bit << 1);
        f = PyFloat_FromDouble((double)s * g->scale + g->offset);
        if (f == NULL) return -1;
        PyList_SetItem(out, i, f); /* steals f */
    }
    return 0;
}

static PyObject *codec_decode(Codec *self, PyObject *const *args, Py_ssize_t nargs)
{
    Py_buffer view;
    PyObject *out;
    if (nargs != 2 || !PyList_Check(args[1])) {
        PyErr_SetString(PyExc_TypeError, "decode(data, out: list)");
        return NULL;
    }
    out = args[1];
    if (PyList_GET_SIZE(out) < self->n) {
        PyErr_SetString(PyExc_IndexError, "decode: out is shorter than the signals");
        return NULL;
    }
    if (PyObject_GetBuffer(args[0], &view, PyBUF_SIMPLE) < 0) return NULL;
    const int r = decode_raw(self, (const unsigned char *)view.buf, view.len, out);
    PyBuffer_Release(&view);
    if (r < 0) return NULL;
    Py_INCREF(out);
    return out;
}

static PyMethodDef codec_methods[] = {
    {"encode", (PyCFunction)codec_encode, METH_O, "FrameCodec.encode"},
    {"decode", (PyCFunction)(void (*)(void))codec_decode, METH_FASTCALL, "FrameCodec.decode"},
    {NULL, NULL, 0, NULL}};

static PyType_Slot codec_slots[] = {{Py_tp_init, codec_init},       {Py_tp_dealloc, codec_dealloc},
                                    {Py_tp_methods, codec_methods}, {Py_tp_new, PyType_GenericNew},
                                    {0, NULL}};

static PyType_Spec codec_spec = {"_can_frames.Codec", sizeof(Codec), 0, Py_TPFLAGS_DEFAULT,
                                 codec_slots};

/* message(cls, timestamp, arbitration_id, is_extended_id, data: bytearray): a new
 * ``cls`` (python-can Message) with the values ``cls(timestamp, arbitration_id,
 * is_extended_id, False, False, None, len(data), data)`` gives (cosim/can_nodes.py _frame),
 * its 12 slots filled directly (no __init__: ~0.9 us less per frame); a class without
 * those member slots, or data that is not a bytearray, takes the call itself. */
enum { M_TS, M_ID, M_EXT, M_RTR, M_ERR, M_CH, M_DLC, M_DATA, M_FD, M_RX, M_BRS, M_ESI, N_MSLOT };
static const char *mslot_names[N_MSLOT] = {
    "timestamp", "arbitration_id", "is_extended_id", "is_remote_frame", "is_error_frame",
    "channel",   "dlc",            "data",           "is_fd",           "is_rx",
    "bitrate_switch", "error_state_indicator"};
static PyTypeObject *mslot_type;
static Py_ssize_t mslot_off[N_MSLOT];

static int learn_mslots(PyTypeObject *tp)
{
    Py_ssize_t off[N_MSLOT];
    for (int i = 0; i < N_MSLOT; i++) {
        PyObject *name = PyUnicode_InternFromString(mslot_names[i]);
        if (name == NULL) return -1;
        PyObject *d = _PyType_Lookup(tp, name); /* borrowed */
        Py_DECREF(name);
        if (d == NULL || !Py_IS_TYPE(d, &PyMemberDescr_Type)) return 0;
        PyMemberDef *m = ((PyMemberDescrObject *)d)->d_member;
        if (m->type != T_OBJECT_EX) return 0;
        off[i] = m->offset;
    }
    memcpy(mslot_off, off, sizeof off);
    mslot_type = tp;
    return 1;
}

static PyObject *message(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 5 || !PyType_Check(args[0])) {
        PyErr_SetString(PyExc_TypeError, "message(cls, timestamp, arbitration_id, ext, data)");
        return NULL;
    }
    PyTypeObject *tp = (PyTypeObject *)args[0];
    PyObject *data = args[4];
    if (tp != mslot_type && learn_mslots(tp) < 0) return NULL;
    if (tp != mslot_type || !PyByteArray_CheckExact(data) || !PyFloat_CheckExact(args[1]) ||
        !PyLong_CheckExact(args[2]) || !PyBool_Check(args[3])) {
        PyObject *dlc = PyLong_FromSsize_t(PyObject_Length(data));
        if (dlc == NULL) return NULL;
        PyObject *r = PyObject_CallFunctionObjArgs(args[0], args[1], args[2], args[3], Py_False,
                                                   Py_False, Py_None, dlc, data, NULL);
        Py_DECREF(dlc);
        return r;
    }
    PyObject *msg = tp->tp_alloc(tp, 0);
    if (msg == NULL) return NULL;
    PyObject *dlc = PyLong_FromSsize_t(PyByteArray_GET_SIZE(data));
    if (dlc == NULL) {
        Py_DECREF(msg);
        return NULL;
    }
    PyObject *v[N_MSLOT] = {args[1], args[2], args[3], Py_False, Py_False, Py_None,
                            dlc,     data,    Py_False, Py_True, Py_False, Py_False};
    for (int i = 0; i < N_MSLOT; i++) {
        PyObject **slot = (PyObject **)((char *)msg + mslot_off[i]);
        if (i != M_DLC) Py_INCREF(v[i]); /* dlc: the new reference moves in */
        *slot = v[i];
    }
    return msg;
}

/* schedule(key, limit, bit_ns, bitrate, data_rate): the exact arbitration of the fast
 * mode's batch on an idle bus (cosim/can_bus.py CanBus.advance with nothing in flight, no
 * error counters, no corruption).  ``key``: the batch list (t_off, arbitration key, bits)
 * per frame in send order, bits an int (classic) or (nominal, data) (CAN FD); times relative
 * to the bus time.  Every arbitration instant is max(bus free, earliest pending ready time);
 * of the frames ready by then the lowest (key, send order) wins; a frame lasts its bits at
 * bit_ns (or rounded up to the ns at bitrate), a CAN FD frame its nominal bits so and its
 * data bits at data_rate.  Returns (order, ends, bits, busy) -- the batch index of each
 * delivered frame, its delivery time, the bits and the busy time -- if every frame is
 * delivered by ``limit``, else None (the caller runs the Python scheduler). */
static long long dur_ns(long long bits, long long bit_ns, long long rate)
{
    return bit_ns ? bits * bit_ns : (bits * 1000000000LL + rate - 1) / rate;
}

static PyObject *schedule(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 5 || !PyList_Check(args[0])) {
        PyErr_SetString(PyExc_TypeError, "schedule(key: list, limit, bit_ns, bitrate, data_rate)");
        return NULL;
    }
    PyObject *key = args[0];
    const long long limit = as_ll(args[1]), bit_ns = as_ll(args[2]);
    const long long rate = as_ll(args[3]), drate = as_ll(args[4]);
    if (PyErr_Occurred()) return NULL;
    const Py_ssize_t n3 = PyList_GET_SIZE(key), n = n3 / 3;
    if (n3 % 3 || n == 0 || n > 4096 || rate <= 0 || drate <= 0) Py_RETURN_NONE;
    long long *t = PyMem_Malloc(sizeof(long long) * 5 * n);
    unsigned long long *k = PyMem_Malloc(sizeof(unsigned long long) * n);
    char *done = PyMem_Calloc(n, 1);
    if (t == NULL || k == NULL || done == NULL) {
        PyMem_Free(t), PyMem_Free(k), PyMem_Free(done);
        return PyErr_NoMemory();
    }
    long long *d = t + n, *bits = t + 2 * n, *ord = t + 3 * n, *end = t + 4 * n;
    PyObject *res = NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *b = PyList_GET_ITEM(key, 3 * i + 2);
        t[i] = as_ll(PyList_GET_ITEM(key, 3 * i));
        k[i] = PyLong_AsUnsignedLongLong(PyList_GET_ITEM(key, 3 * i + 1));
        if (PyTuple_Check(b) && PyTuple_GET_SIZE(b) == 2) { /* CAN FD: nominal, data */
            const long long nb = as_ll(PyTuple_GET_ITEM(b, 0));
            const long long db = as_ll(PyTuple_GET_ITEM(b, 1));
            bits[i] = nb + db;
            d[i] = dur_ns(nb, bit_ns, rate) + dur_ns(db, 0, drate);
        } else {
            bits[i] = as_ll(b);
            d[i] = dur_ns(bits[i], bit_ns, rate);
        }
        if (PyErr_Occurred()) goto out;
        if (t[i] < 0) { /* sent before the bus time: not a batch of this advance */
            res = Py_None;
            Py_INCREF(res);
            goto out;
        }
    }
    long long free = 0, total_bits = 0, busy = 0;
    for (Py_ssize_t m = 0; m < n; m++) {
        long long first = -1;
        for (Py_ssize_t i = 0; i < n; i++)
            if (!done[i] && (first < 0 || t[i] < first)) first = t[i];
        const long long start = first > free ? first : free;
        if (start >= limit) { /* arbitration at the advance's end: not this advance */
            res = Py_None;
            Py_INCREF(res);
            goto out;
        }
        Py_ssize_t w = -1;
        for (Py_ssize_t i = 0; i < n; i++) /* lowest key, then send order */
            if (!done[i] && t[i] <= start && (w < 0 || k[i] < k[w])) w = i;
        const long long e = start + d[w];
        if (e > limit) { /* still in transmission at the advance's end */
            res = Py_None;
            Py_INCREF(res);
            goto out;
        }
        done[w] = 1;
        ord[m] = w;
        end[m] = e;
        free = e;
        total_bits += bits[w];
        busy += d[w];
    }
    {
        PyObject *o = PyTuple_New(n), *en = PyTuple_New(n);
        if (o == NULL || en == NULL) {
            Py_XDECREF(o), Py_XDECREF(en);
            goto out;
        }
        for (Py_ssize_t m = 0; m < n; m++) {
            PyTuple_SET_ITEM(o, m, PyLong_FromLongLong(ord[m]));
            PyTuple_SET_ITEM(en, m, PyLong_FromLongLong(end[m]));
        }
        if (PyErr_Occurred()) {
            Py_DECREF(o), Py_DECREF(en);
            goto out;
        }
        res = Py_BuildValue("(NNLL)", o, en, total_bits, busy);
    }
out:
    PyMem_Free(t), PyMem_Free(k), PyMem_Free(done);
    return res;
}

/* CanBus */
ATTR(_now_ns); ATTR(_batch_msgs); ATTR(_batch_key); ATTR(_idle); ATTR(_patterns); ATTR(_batch);
ATTR(now); ATTR(name); ATTR(_free_ns); ATTR(frames_delivered); ATTR(bits_transmitted);
ATTR(_busy_done_ns); ATTR(_win_max_latency_ns); ATTR(deadline_misses); ATTR(counted_misses);
ATTR(_dirty); ATTR(delivered_ns); ATTR(listeners);
/* _Pattern */
ATTR(last); ATTR(identity); ATTR(order); ATTR(ends); ATTR(frames); ATTR(bits); ATTR(busy);
ATTR(max_latency); ATTR(misses); ATTR(unfolded);
/* DriveNode, ControllerNode, FrameCodec */
ATTR(last_command_ns); ATTR(armed_ns); ATTR(timed_out); ATTR(command_timeout_ns); ATTR(timeouts);
ATTR(enabled); ATTR(fault); ATTR(_fb_values); ATTR(_fb_idx); ATTR(_fb); ATTR(encode);
ATTR(decode); ATTR(frame_id); ATTR(is_extended); ATTR(_cmd); ATTR(_cmd_values); ATTR(_cmd_idx);
ATTR(rx_errors); ATTR(tau_setpoint_received); ATTR(last_counter); ATTR(counter_errors);
ATTR(commands_received); ATTR(_fb_slots); ATTR(q); ATTR(qd); ATTR(tau_meas);
ATTR(winding_temp_degC); ATTR(status); ATTR(frames_received); ATTR(last_feedback_ns);
ATTR(_cmd_slots); ATTR(_counter); ATTR(_sync_id); ATTR(_sync_ext); ATTR(hold_on_timeout);
static Attr *ATTRS[] = {
    &A__now_ns, &A__batch_msgs, &A__batch_key, &A__idle, &A__patterns, &A__batch, &A_now,
    &A_name, &A__free_ns, &A_frames_delivered, &A_bits_transmitted, &A__busy_done_ns,
    &A__win_max_latency_ns, &A_deadline_misses, &A_counted_misses, &A__dirty, &A_delivered_ns,
    &A_listeners, &A_last, &A_identity, &A_order, &A_ends, &A_frames, &A_bits, &A_busy,
    &A_max_latency, &A_misses, &A_unfolded, &A_last_command_ns, &A_armed_ns, &A_timed_out,
    &A_command_timeout_ns, &A_timeouts, &A_enabled, &A_fault, &A__fb_values, &A__fb_idx, &A__fb,
    &A_encode, &A_decode, &A_frame_id, &A_is_extended, &A__cmd, &A__cmd_values, &A__cmd_idx,
    &A_rx_errors, &A_tau_setpoint_received, &A_last_counter, &A_counter_errors,
    &A_commands_received, &A__fb_slots, &A_q, &A_qd, &A_tau_meas, &A_winding_temp_degC,
    &A_status, &A_frames_received, &A_last_feedback_ns, &A__cmd_slots, &A__counter,
    &A__sync_id, &A__sync_ext, &A_hold_on_timeout};
static Attr A_counted_misses_p = {"counted_misses", NULL, NULL, 0}; /* _Pattern's */

static int intern_attrs(void)
{
    for (size_t i = 0; i < sizeof ATTRS / sizeof ATTRS[0]; i++)
        if (intern_attr(ATTRS[i]) < 0) return -1;
    A_counted_misses_p.name = A_counted_misses.name;
    Py_INCREF(A_counted_misses_p.name);
    return 0;
}

/* a python-can Message slot (mslot_off) set to v, or the attribute */
static int set_mslot(PyObject *m, int i, PyObject *v)
{
    if (Py_TYPE(m) != mslot_type && learn_mslots(Py_TYPE(m)) < 0) return -1;
    if (Py_TYPE(m) == mslot_type) {
        PyObject **p = (PyObject **)((char *)m + mslot_off[i]), *old = *p;
        Py_INCREF(v);
        *p = v;
        Py_XDECREF(old);
        return 0;
    }
    return PyObject_SetAttrString(m, mslot_names[i], v);
}

/* bus._batch.now = bus._now_ns = t (an advance's first statements): 0, or -1 on an error */
static int bus_to(PyObject *bus, PyObject *t_obj)
{
    PyObject *b = aget(bus, &A__batch);
    if (b == NULL) return -1;
    int r = 0;
    if (Py_TYPE(b) == batch_type) { /* its member, without the descriptor */
        const long long t = as_ll(t_obj);
        if (t == -1 && PyErr_Occurred()) r = -1;
        else ((Batch *)b)->now = t;
    } else if (b != Py_None) r = PyObject_SetAttr(b, A_now.name, t_obj);
    Py_DECREF(b);
    return r < 0 ? -1 : aset(bus, &A__now_ns, t_obj);
}

/* a replay's counts: the bus free from now + last on, the pattern's frames, bits, busy time,
 * latency and deadline misses added to the bus's, the pattern's unfolded hits (and the bus's
 * _dirty list at its first); 0, or -1 on an error */
static int add_pattern(PyObject *bus, PyObject *p, long long now, long long last)
{
    int ok = 1;
    if (aset_ll(bus, &A__free_ns, now + last) < 0) return -1;
    const long long frames = aget_ll(p, &A_frames, &ok), bits = aget_ll(p, &A_bits, &ok),
                    busy = aget_ll(p, &A_busy, &ok), lat = aget_ll(p, &A_max_latency, &ok),
                    misses = aget_ll(p, &A_misses, &ok);
    if (!ok) return -1;
    if (aadd_ll(bus, &A_frames_delivered, frames) < 0 ||
        aadd_ll(bus, &A_bits_transmitted, bits) < 0 || aadd_ll(bus, &A__busy_done_ns, busy) < 0)
        return -1;
    const long long win = aget_ll(bus, &A__win_max_latency_ns, &ok);
    if (!ok || (lat > win && aset_ll(bus, &A__win_max_latency_ns, lat) < 0)) return -1;
    if (misses) {
        const long long cm = aget_ll(p, &A_counted_misses_p, &ok);
        if (!ok || aadd_ll(bus, &A_deadline_misses, misses) < 0 ||
            aadd_ll(bus, &A_counted_misses, cm) < 0)
            return -1;
    }
    const long long unfolded = aget_ll(p, &A_unfolded, &ok);
    if (!ok) return -1;
    if (!unfolded) {
        PyObject *dirty = aget(bus, &A__dirty);
        if (dirty == NULL) return -1;
        const int r = PyList_Check(dirty) ? PyList_Append(dirty, p) : -1;
        if (r < 0 && !PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "replay: _dirty");
        Py_DECREF(dirty);
        if (r < 0) return -1;
    }
    if (aset_ll(p, &A_unfolded, unfolded + 1) < 0) return -1;
    return 0;
}

/* The statements of CanBus._advance_fast_py from ``self._now_ns = t_ns`` on, for a pattern
 * ``p`` of the batch (``order`` / ``ends`` checked against it: indices in range, ints): the
 * frames delivered, bus and pattern statistics, listeners.  Returns the delivered list (a new
 * reference) or NULL with an exception. */
static PyObject *apply(PyObject *bus, PyObject *t_obj, long long now, PyObject *p,
                       PyObject *msgs, PyObject *key, PyObject *order, PyObject *ends)
{
    PyObject *v = NULL, *out = NULL, *out_ns = NULL, *name = NULL, *result = NULL;
    int ok = 1;
    const Py_ssize_t nb = PyList_GET_SIZE(msgs);
    const long long last = aget_ll(p, &A_last, &ok);
    if (!ok) goto done;
    if (bus_to(bus, t_obj) < 0) goto done;
    if ((v = aget(p, &A_identity)) == NULL) goto done;
    if (v == Py_True) {
        if ((out = PyList_GetSlice(msgs, 0, nb)) == NULL) goto done;
    } else {
        if ((out = PyList_New(nb)) == NULL) goto done;
        for (Py_ssize_t j = 0; j < nb; j++) {
            PyObject *m = PyList_GET_ITEM(msgs, PyLong_AsSsize_t(PyTuple_GET_ITEM(order, j)));
            Py_INCREF(m);
            PyList_SET_ITEM(out, j, m);
        }
    }
    if (PyList_SetSlice(msgs, 0, nb, NULL) < 0) goto done;
    if (PyList_SetSlice(key, 0, PyList_GET_SIZE(key), NULL) < 0) goto done;
    if ((out_ns = PyList_New(nb)) == NULL) goto done;
    if ((name = aget(bus, &A_name)) == NULL) goto done;
    for (Py_ssize_t j = 0; j < nb; j++) {
        PyObject *m = PyList_GET_ITEM(out, j), *ts, *ch;
        const long long end = now + as_ll(PyTuple_GET_ITEM(ends, j));
        PyObject *e = PyLong_FromLongLong(end);
        if (e == NULL) goto done;
        PyList_SET_ITEM(out_ns, j, e);
        /* end / NS_PER_S: an exact double below 2^53 ns, so the IEEE division rounds as
         * Python's int / int does; beyond, Python's own division */
        if (end >= 0 && end < (1LL << 53)) ts = PyFloat_FromDouble((double)end / 1e9);
        else {
            PyObject *g = PyLong_FromLong(1000000000L);
            ts = g == NULL ? NULL : PyNumber_TrueDivide(e, g);
            Py_XDECREF(g);
        }
        if (ts == NULL) goto done;
        const int r = set_mslot(m, M_TS, ts);
        Py_DECREF(ts);
        if (r < 0) goto done;
        if (Py_TYPE(m) == mslot_type) {
            ch = *(PyObject **)((char *)m + mslot_off[M_CH]);
            Py_XINCREF(ch);
        } else ch = PyObject_GetAttrString(m, "channel");
        if (ch == NULL) {
            if (!PyErr_Occurred()) PyErr_SetString(PyExc_AttributeError, "channel");
            goto done;
        }
        Py_DECREF(ch); /* only compared with None */
        if (ch == Py_None && set_mslot(m, M_CH, name) < 0) goto done;
    }
    if (add_pattern(bus, p, now, last) < 0) goto done;
    if (aset(bus, &A_delivered_ns, out_ns) < 0) goto done;
    Py_CLEAR(v);
    if ((v = aget(bus, &A_listeners)) == NULL) goto done;
    if (PyList_Check(v) ? PyList_GET_SIZE(v) > 0 : PyObject_IsTrue(v)) {
        PyObject *it = PyObject_GetIter(v), *listen;
        if (it == NULL) goto done;
        while ((listen = PyIter_Next(it)) != NULL) {
            PyObject *r = PyObject_CallOneArg(listen, out);
            Py_DECREF(listen);
            if (r == NULL) break;
            Py_DECREF(r);
        }
        Py_DECREF(it);
        if (PyErr_Occurred()) goto done;
    }
    result = out;
done:
    Py_XINCREF(result);
    Py_XDECREF(v);
    Py_XDECREF(out);
    Py_XDECREF(out_ns);
    Py_XDECREF(name);
    return result;
}

/* The checks of a pattern against the batch (the Python path decides otherwise): 1 when
 * ``order`` / ``ends`` are tuples of the batch's length with indices in range and int ends,
 * 0 when not, -1 on an error. */
static int pattern_fits(PyObject *order, PyObject *ends, Py_ssize_t nb)
{
    if (!PyTuple_CheckExact(order) || !PyTuple_CheckExact(ends) ||
        PyTuple_GET_SIZE(ends) != PyTuple_GET_SIZE(order) || PyTuple_GET_SIZE(order) != nb)
        return 0;
    for (Py_ssize_t j = 0; j < nb; j++) { /* the indices, before anything changes */
        const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(order, j));
        if (i < 0 || i >= nb || !PyLong_CheckExact(PyTuple_GET_ITEM(ends, j))) {
            PyErr_Clear();
            return 0;
        }
    }
    return 1;
}

/* a pattern p for a batch of n frames on the bus at time now, advanced to lim: 1 usable
 * (*last, and the order and ends tuples as new references), 0 not (it runs past lim or does
 * not fit the batch), -1 on an error */
static int pattern_usable(PyObject *p, long long now, long long lim, Py_ssize_t n,
                          long long *last, PyObject **order, PyObject **ends)
{
    int ok = 1;
    *order = *ends = NULL;
    *last = aget_ll(p, &A_last, &ok);
    if (!ok) return -1;
    if (now + *last > lim) return 0; /* runs past the advance: the Python path */
    if ((*order = aget(p, &A_order)) == NULL) return -1;
    if ((*ends = aget(p, &A_ends)) == NULL) {
        Py_CLEAR(*order);
        return -1;
    }
    const int fits = pattern_fits(*order, *ends, n);
    if (fits <= 0) {
        Py_CLEAR(*order);
        Py_CLEAR(*ends);
    }
    return fits;
}

/* replay(bus, t_ns) -> list | None: the cache-hit path of cosim/can_bus.py
 * CanBus._advance_fast, the same statements in the same order: the batch sent since the last
 * advance on the idle bus matches a cached pattern whose frames all end by t_ns -> set the bus
 * time, deliver the batch in the pattern's order with its delivery times (``timestamp`` in s,
 * ``channel`` = the bus name where None), add the pattern's counts to the bus statistics and
 * call the listeners.  None (nothing changed) for everything else: the Python path runs. */
static PyObject *replay(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "replay(bus, t_ns)");
        return NULL;
    }
    PyObject *bus = args[0], *msgs = NULL, *key = NULL, *v = NULL, *pk = NULL, *patterns = NULL;
    PyObject *p = NULL, *order = NULL, *ends = NULL, *result = NULL;
    int ok = 1;
    const long long t = as_ll(args[1]);
    if (t == -1 && PyErr_Occurred()) return NULL;
    const long long now = aget_ll(bus, &A__now_ns, &ok);
    if (!ok) return NULL;
    if (t < now) Py_RETURN_NONE; /* the Python path raises */
    if ((msgs = aget(bus, &A__batch_msgs)) == NULL) goto done;
    if ((key = aget(bus, &A__batch_key)) == NULL) goto done;
    if (!PyList_CheckExact(msgs) || !PyList_CheckExact(key) || PyList_GET_SIZE(msgs) == 0) {
        result = Py_None;
        goto done;
    }
    if ((v = aget(bus, &A__idle)) == NULL) goto done;
    if (v != Py_True) {
        result = Py_None;
        goto done;
    }
    if ((pk = PyList_AsTuple(key)) == NULL) goto done;
    if ((patterns = aget(bus, &A__patterns)) == NULL) goto done;
    if (!PyDict_CheckExact(patterns)) {
        result = Py_None;
        goto done;
    }
    p = PyDict_GetItemWithError(patterns, pk); /* borrowed */
    if (p == NULL) {
        if (!PyErr_Occurred()) result = Py_None;
        goto done;
    }
    Py_INCREF(p);
    long long last;
    const int fits = pattern_usable(p, now, t, PyList_GET_SIZE(msgs), &last, &order, &ends);
    if (fits <= 0) {
        if (fits == 0) result = Py_None; /* runs past t, or not a pattern of this batch */
        goto done;
    }
    /* the hit: from here on the bus changes (the Python statements after the checks) */
    result = apply(bus, args[1], now, p, msgs, key, order, ends); /* a new reference */
    goto cleanup;
done:
    Py_XINCREF(result);
cleanup:
    Py_XDECREF(msgs);
    Py_XDECREF(key);
    Py_XDECREF(v);
    Py_XDECREF(pk);
    Py_XDECREF(patterns);
    Py_XDECREF(p);
    Py_XDECREF(order);
    Py_XDECREF(ends);
    return result;
}

/* apply_pattern(bus, t_ns, p): the replay of CanBus._advance_fast_py for a pattern found or
 * made by the Python path (a new pattern scheduled in C: its statements from
 * ``self._now_ns = t_ns`` on) -- the delivered list, or None when ``p`` does not fit the
 * batch (nothing changed: the Python statements run). */
static PyObject *apply_pattern(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "apply_pattern(bus, t_ns, pattern)");
        return NULL;
    }
    PyObject *bus = args[0], *p = args[2], *msgs = NULL, *key = NULL, *order = NULL;
    PyObject *ends = NULL, *result = NULL;
    int ok = 1;
    const long long now = aget_ll(bus, &A__now_ns, &ok);
    if (!ok) return NULL;
    if ((msgs = aget(bus, &A__batch_msgs)) == NULL || (key = aget(bus, &A__batch_key)) == NULL ||
        (order = aget(p, &A_order)) == NULL || (ends = aget(p, &A_ends)) == NULL)
        goto done;
    if (!PyList_CheckExact(msgs) || !PyList_CheckExact(key)) {
        result = Py_None;
        goto done;
    }
    const int fits = pattern_fits(order, ends, PyList_GET_SIZE(msgs));
    if (fits <= 0) {
        if (fits == 0) result = Py_None;
        goto done;
    }
    result = apply(bus, args[1], now, p, msgs, key, order, ends); /* a new reference */
    goto cleanup;
done:
    Py_XINCREF(result);
cleanup:
    Py_XDECREF(msgs);
    Py_XDECREF(key);
    Py_XDECREF(order);
    Py_XDECREF(ends);
    return result;
}

/* pattern_stats(key, msgs, order, ends, deadlines, counted) -> (max_latency, per_id, misses,
 * counted_misses): the statistics of cosim/can_bus.py _Pattern.__init__, the same
 * statements: latency = ends[j] - key[3 * order[j]] (ready -> delivery) of each delivered
 * frame j; per arbitration id, in the order the ids first appear among the deliveries,
 * (id, frames, latency sum, min, max, deadline misses), a miss being a latency above the
 * id's entry in ``deadlines`` (a dict); ``counted``: a frozenset of ids.  None when a value
 * does not fit the C integers or a frame is not a Message of message()'s class (the Python
 * statements run). */
static PyObject *pattern_stats(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 6 || !PyTuple_CheckExact(args[0]) || !PyList_CheckExact(args[1]) ||
        !PyTuple_CheckExact(args[2]) || !PyTuple_CheckExact(args[3]) ||
        !PyDict_CheckExact(args[4]) || !PyFrozenSet_CheckExact(args[5])) {
        PyErr_SetString(PyExc_TypeError,
                        "pattern_stats(key: tuple, msgs: list, order: tuple, ends: tuple, "
                        "deadlines: dict, counted: frozenset)");
        return NULL;
    }
    PyObject *key = args[0], *msgs = args[1], *order = args[2], *ends = args[3];
    PyObject *deadlines = args[4], *counted = args[5];
    const Py_ssize_t n = PyTuple_GET_SIZE(order);
    if (n == 0 || PyTuple_GET_SIZE(ends) != n || n > 256) Py_RETURN_NONE;
    PyObject *ids[256]; /* borrowed from the messages (alive: msgs holds them) */
    long long lat[256], dl[256];
    int has_dl[256], slot[256], n_ids = 0;
    long long max_lat = 0;
    for (Py_ssize_t j = 0; j < n; j++) {
        const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(order, j));
        if (i < 0 || i >= PyList_GET_SIZE(msgs) || 3 * i >= PyTuple_GET_SIZE(key)) {
            PyErr_Clear();
            Py_RETURN_NONE;
        }
        int of = 0;
        const long long e = PyLong_AsLongLongAndOverflow(PyTuple_GET_ITEM(ends, j), &of);
        if (of || (e == -1 && PyErr_Occurred())) {
            PyErr_Clear();
            Py_RETURN_NONE;
        }
        const long long r = PyLong_AsLongLongAndOverflow(PyTuple_GET_ITEM(key, 3 * i), &of);
        if (of || (r == -1 && PyErr_Occurred())) {
            PyErr_Clear();
            Py_RETURN_NONE;
        }
        lat[j] = e - r;
        if (j == 0 || lat[j] > max_lat) max_lat = lat[j];
        PyObject *m = PyList_GET_ITEM(msgs, i), *aid;
        if (mslot_type == NULL || Py_TYPE(m) != mslot_type) Py_RETURN_NONE; /* Python's */
        aid = *(PyObject **)((char *)m + mslot_off[M_ID]); /* the message holds it */
        if (aid == NULL || !PyLong_CheckExact(aid)) Py_RETURN_NONE;
        int k = 0; /* the id's slot: the ids seen so far are few (one per node) */
        while (k < n_ids) {
            const int eq = PyObject_RichCompareBool(ids[k], aid, Py_EQ);
            if (eq < 0) return NULL;
            if (eq) break;
            k++;
        }
        if (k == n_ids) {
            ids[n_ids++] = aid;
            PyObject *d = PyDict_GetItemWithError(deadlines, aid); /* borrowed */
            if (d == NULL && PyErr_Occurred()) return NULL;
            has_dl[k] = d != NULL;
            if (d != NULL) {
                dl[k] = PyLong_AsLongLongAndOverflow(d, &of);
                if (of || (dl[k] == -1 && PyErr_Occurred())) {
                    PyErr_Clear();
                    Py_RETURN_NONE;
                }
            }
        }
        slot[j] = k;
    }
    long long cnt[256] = {0}, sum[256] = {0}, lo[256], hi[256], miss[256] = {0};
    for (Py_ssize_t j = 0; j < n; j++) {
        const int k = slot[j];
        const long long x = lat[j];
        const int mi = has_dl[k] && x > dl[k];
        if (cnt[k] == 0) lo[k] = hi[k] = x;
        else {
            if (x < lo[k]) lo[k] = x;
            if (x > hi[k]) hi[k] = x;
        }
        cnt[k] += 1;
        sum[k] += x;
        miss[k] += mi;
    }
    long long misses = 0, counted_misses = 0;
    PyObject *per = PyTuple_New(n_ids);
    if (per == NULL) return NULL;
    for (int k = 0; k < n_ids; k++) {
        PyObject *row = Py_BuildValue("(OLLLLL)", ids[k], cnt[k], sum[k], lo[k], hi[k], miss[k]);
        if (row == NULL) {
            Py_DECREF(per);
            return NULL;
        }
        PyTuple_SET_ITEM(per, k, row);
        misses += miss[k];
        const int c = PySet_Contains(counted, ids[k]);
        if (c < 0) {
            Py_DECREF(per);
            return NULL;
        }
        if (c) counted_misses += miss[k];
    }
    return Py_BuildValue("(LNLL)", max_lat, per, misses, counted_misses);
}

/* ---- the DBC nodes' per-frame methods (cosim/can_nodes.py), the same statements on the
 * same objects (their slots): the Python methods stay the reference and the objects the
 * owners of the state (tests/cosim/test_can_nodes_fast.py compares both on the same frames).
 * An encode's ValueError goes to the Python caller, which raises the StepError the Python
 * path raises. */
#define NEVER_NS (-(1LL << 62)) /* cosim/can_nodes.py NEVER_NS */

/* codec.<a>(args...) for a FrameCodec (its C Codec's bound methods) */
static PyObject *codec_call(PyObject *codec, Attr *a, PyObject *const *args, size_t n)
{
    PyObject *f = aget(codec, a), *r;
    if (f == NULL) return NULL;
    r = PyObject_Vectorcall(f, args, n, NULL);
    Py_DECREF(f);
    return r;
}

/* message(cls, ts, codec.frame_id, codec.is_extended, data) */
static PyObject *codec_message(PyObject *cls, PyObject *ts, PyObject *codec, PyObject *data)
{
    PyObject *fid = aget(codec, &A_frame_id), *ext = NULL, *r = NULL;
    if (fid != NULL && (ext = aget(codec, &A_is_extended)) != NULL) {
        PyObject *a[5] = {cls, ts, fid, ext, data};
        r = message(NULL, a, 5);
    }
    Py_XDECREF(fid);
    Py_XDECREF(ext);
    return r;
}

/* DriveNode.check_timeout(t_ns) without its return value: 0, or -1 on an error */
static int drive_check_timeout(PyObject *node, long long t)
{
    int ok = 1, to;
    long long last = aget_ll(node, &A_last_command_ns, &ok);
    if (ok && last == NEVER_NS) last = aget_ll(node, &A_armed_ns, &ok);
    if (!ok || (to = atruth(node, &A_timed_out)) < 0) return -1;
    if (to || last == NEVER_NS) return 0;
    const long long limit = aget_ll(node, &A_command_timeout_ns, &ok);
    if (!ok) return -1;
    if (t - last > limit) {
        if (aset(node, &A_timed_out, Py_True) < 0) return -1;
        return aadd_ll(node, &A_timeouts, 1);
    }
    return 0;
}

/* t_ns / 1e9 as Python computes it (int -> float, then the division) */
static PyObject *seconds(PyObject *t_ns)
{
    const double d = PyLong_AsDouble(t_ns);
    if (d == -1.0 && PyErr_Occurred()) return NULL;
    return PyFloat_FromDouble(d / 1e9);
}

/* an encode's ValueError of a node's frame -> node._encode_failed(err, t_ns), which raises
 * the node's StepError (the Python path's); other errors pass unchanged */
static void encode_failed(PyObject *node, PyObject *t_ns)
{
    if (!PyErr_ExceptionMatches(PyExc_ValueError)) return;
    PyObject *type, *value, *tb, *r;
    PyErr_Fetch(&type, &value, &tb);
    PyErr_NormalizeException(&type, &value, &tb);
    if (tb != NULL) PyException_SetTraceback(value, tb);
    r = PyObject_CallMethod(node, "_encode_failed", "OO", value, t_ns);
    Py_XDECREF(type);
    Py_XDECREF(value);
    Py_XDECREF(tb);
    if (r != NULL) { /* it raises; a return is a bug of its own */
        Py_DECREF(r);
        PyErr_SetString(PyExc_RuntimeError, "_encode_failed returned");
    }
}

/* drive_feedback(cls, node, q, qd, tau_meas, winding_temp_degC, t_ns) -> Message:
 * DriveNode.feedback_frame (check_timeout, the status property, encode, _frame); an
 * encode's error raises the drive's StepError (through DriveNode._encode_failed) */
static PyObject *drive_feedback(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 7) {
        PyErr_SetString(PyExc_TypeError, "drive_feedback(cls, node, q, qd, tau, tw, t_ns)");
        return NULL;
    }
    PyObject *node = args[1], *v = NULL, *idx = NULL, *fb = NULL, *st = NULL, *data = NULL;
    PyObject *ts = NULL, *r = NULL;
    const long long t = as_ll(args[6]);
    if (t == -1 && PyErr_Occurred()) return NULL;
    if (drive_check_timeout(node, t) < 0) return NULL;
    const int en = atruth(node, &A_enabled), fa = atruth(node, &A_fault),
              to = atruth(node, &A_timed_out);
    if (en < 0 || fa < 0 || to < 0) return NULL;
    if ((v = aget(node, &A__fb_values)) == NULL) goto done;
    if ((idx = aget(node, &A__fb_idx)) == NULL) goto done;
    if (!PyTuple_Check(idx) || PyTuple_GET_SIZE(idx) != 5) {
        PyErr_SetString(PyExc_TypeError, "drive_feedback: _fb_idx");
        goto done;
    }
    if ((st = PyLong_FromLong((en ? 0x01 : 0) | (fa ? 0x02 : 0) | (to ? 0x04 : 0))) == NULL)
        goto done;
    for (int k = 0; k < 5; k++)
        if (PyObject_SetItem(v, PyTuple_GET_ITEM(idx, k), k < 4 ? args[2 + k] : st) < 0)
            goto done;
    if ((fb = aget(node, &A__fb)) == NULL) goto done;
    if ((data = codec_call(fb, &A_encode, &v, 1)) == NULL) {
        encode_failed(node, args[6]);
        goto done;
    }
    if ((ts = seconds(args[6])) == NULL) goto done;
    r = codec_message(args[0], ts, fb, data);
done:
    Py_XDECREF(v);
    Py_XDECREF(idx);
    Py_XDECREF(fb);
    Py_XDECREF(st);
    Py_XDECREF(data);
    Py_XDECREF(ts);
    return r;
}

/* codec.decode(msg.data, values): 1 decoded, 0 a ValueError (cleared), -1 another error */
static int decode_into(PyObject *codec, PyObject *msg, PyObject *values)
{
    PyObject *data, *r;
    if (Py_TYPE(msg) != slot_type) learn_slots(Py_TYPE(msg));
    if ((data = get(msg, A_DATA)) == NULL) return -1;
    PyObject *a[2] = {data, values};
    r = codec_call(codec, &A_decode, a, 2);
    Py_DECREF(data);
    if (r != NULL) {
        Py_DECREF(r);
        return 1;
    }
    if (PyErr_ExceptionMatches(PyExc_ValueError)) {
        PyErr_Clear();
        return 0;
    }
    return -1;
}

/* seq[i] (a new reference) and seq[i] = v: a list's item directly for an int index in
 * range, else the generic subscript (the same results and errors) */
static PyObject *item_at(PyObject *seq, PyObject *i)
{
    if (PyList_CheckExact(seq) && PyLong_CheckExact(i)) {
        const Py_ssize_t k = PyLong_AsSsize_t(i);
        if (k >= 0 && k < PyList_GET_SIZE(seq)) return Py_NewRef(PyList_GET_ITEM(seq, k));
        PyErr_Clear();
    }
    return PyObject_GetItem(seq, i);
}

static int set_at(PyObject *seq, PyObject *i, PyObject *v)
{
    if (PyList_CheckExact(seq) && PyLong_CheckExact(i)) {
        const Py_ssize_t k = PyLong_AsSsize_t(i);
        if (k >= 0 && k < PyList_GET_SIZE(seq)) return PyList_SetItem(seq, k, Py_NewRef(v));
        PyErr_Clear();
    }
    return PyObject_SetItem(seq, i, v);
}

/* the rest of DriveNode.on_frame once the command is decoded into v (its _cmd_values):
 * the setpoint, enable, rolling counter, time t_obj and counts; 0, or -1 on an error */
static int drive_store(PyObject *node, PyObject *v, PyObject *t_obj)
{
    PyObject *idx = NULL, *x = NULL, *cnt = NULL;
    int ok = 1, r = -1;
    if ((idx = aget(node, &A__cmd_idx)) == NULL) goto done;
    if (!PyTuple_Check(idx) || PyTuple_GET_SIZE(idx) != 3) {
        PyErr_SetString(PyExc_TypeError, "drive_command_in: _cmd_idx");
        goto done;
    }
    if ((x = item_at(v, PyTuple_GET_ITEM(idx, 0))) == NULL) goto done;
    if (aset(node, &A_tau_setpoint_received, x) < 0) goto done;
    Py_CLEAR(x);
    if ((x = item_at(v, PyTuple_GET_ITEM(idx, 1))) == NULL) goto done;
    const double e = PyFloat_AsDouble(x); /* v[ie] != 0.0 (a decoded float) */
    if (e == -1.0 && PyErr_Occurred()) goto done;
    if (aset(node, &A_enabled, e != 0.0 ? Py_True : Py_False) < 0) goto done;
    Py_CLEAR(x);
    if ((x = item_at(v, PyTuple_GET_ITEM(idx, 2))) == NULL) goto done;
    if ((cnt = PyNumber_Long(x)) == NULL) goto done;
    const long long counter = as_ll(cnt);
    const long long last = aget_ll(node, &A_last_counter, &ok);
    if ((counter == -1 && PyErr_Occurred()) || !ok) goto done;
    if (last >= 0 && counter != ((last + 1) & 15) && aadd_ll(node, &A_counter_errors, 1) < 0)
        goto done;
    if (aset(node, &A_last_counter, cnt) < 0 || aset(node, &A_last_command_ns, t_obj) < 0 ||
        aadd_ll(node, &A_commands_received, 1) < 0 || aset(node, &A_timed_out, Py_False) < 0)
        goto done;
    r = 0;
done:
    Py_XDECREF(idx);
    Py_XDECREF(x);
    Py_XDECREF(cnt);
    return r;
}

/* drive_command_in(node, msg, t_ns): DriveNode.on_frame */
static PyObject *drive_command_in(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "drive_command_in(node, msg, t_ns)");
        return NULL;
    }
    PyObject *node = args[0], *msg = args[1], *cmd = NULL, *fid = NULL, *cid = NULL;
    PyObject *v = NULL, *r = NULL;
    int ne;
    if ((cmd = aget(node, &A__cmd)) == NULL) goto done;
    if (Py_TYPE(msg) != slot_type) learn_slots(Py_TYPE(msg));
    if ((fid = get(msg, A_ID)) == NULL || (cid = aget(cmd, &A_frame_id)) == NULL) goto done;
    if ((ne = PyObject_RichCompareBool(fid, cid, Py_NE)) < 0) goto done;
    if (ne) { /* not this drive's command */
        r = Py_None;
        goto done;
    }
    if ((v = aget(node, &A__cmd_values)) == NULL) goto done;
    const int d = decode_into(cmd, msg, v);
    if (d < 0) goto done;
    if (d == 0) {
        if (aadd_ll(node, &A_rx_errors, 1) == 0) r = Py_None;
        goto done;
    }
    if (drive_store(node, v, args[2]) == 0) r = Py_None;
done:
    Py_XINCREF(r);
    Py_XDECREF(cmd);
    Py_XDECREF(fid);
    Py_XDECREF(cid);
    Py_XDECREF(v);
    return r;
}

/* node.<a>[i] = v */
static int set_in_list_attr(PyObject *node, Attr *a, PyObject *i, PyObject *v)
{
    PyObject *l = aget(node, a);
    int r;
    if (l == NULL) return -1;
    r = set_at(l, i, v);
    Py_DECREF(l);
    return r;
}

/* the rest of ControllerNode.on_frame once drive i's feedback is decoded into v (its
 * slot's list; ix the slot's 5 indices): the values into the node's lists, the count and
 * time t_obj; 0, or -1 on an error */
static int ctrl_store(PyObject *node, PyObject *i, PyObject *v, PyObject *ix, PyObject *t_obj)
{
    PyObject *x = NULL, *fr = NULL, *inc = NULL;
    int r = -1;
    Attr *names[4] = {&A_q, &A_qd, &A_tau_meas, &A_winding_temp_degC};
    for (int k = 0; k < 4; k++) {
        if ((x = item_at(v, PyTuple_GET_ITEM(ix, k))) == NULL) goto done;
        if (set_in_list_attr(node, names[k], i, x) < 0) goto done;
        Py_CLEAR(x);
    }
    PyObject *sv = item_at(v, PyTuple_GET_ITEM(ix, 4));
    if (sv == NULL) goto done;
    x = PyNumber_Long(sv); /* int(v[istat]) */
    Py_DECREF(sv);
    if (x == NULL || set_in_list_attr(node, &A_status, i, x) < 0) goto done;
    Py_CLEAR(x);
    if ((fr = aget(node, &A_frames_received)) == NULL) goto done;
    if ((x = item_at(fr, i)) == NULL) goto done;
    PyObject *one = PyLong_FromLong(1);
    if (one == NULL) goto done;
    inc = PyNumber_Add(x, one);
    Py_DECREF(one);
    if (inc == NULL || set_at(fr, i, inc) < 0) goto done;
    if (set_in_list_attr(node, &A_last_feedback_ns, i, t_obj) < 0) goto done;
    r = 0;
done:
    Py_XDECREF(x);
    Py_XDECREF(fr);
    Py_XDECREF(inc);
    return r;
}

static int tuple_of(PyObject *o, Py_ssize_t n) /* a tuple of n items */
{
    return PyTuple_Check(o) && PyTuple_GET_SIZE(o) == n;
}

/* a feedback slot of ControllerNode._fb_slots: (i, codec, values, 5 indices) */
static int fb_slot_ok(PyObject *slot)
{
    return tuple_of(slot, 4) && tuple_of(PyTuple_GET_ITEM(slot, 3), 5);
}

/* ctrl_feedback_in(node, msg, t_ns): ControllerNode.on_frame */
static PyObject *ctrl_feedback_in(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "ctrl_feedback_in(node, msg, t_ns)");
        return NULL;
    }
    PyObject *node = args[0], *msg = args[1], *slots = NULL, *fid = NULL, *r = NULL;
    if ((slots = aget(node, &A__fb_slots)) == NULL) goto done;
    if (!PyDict_CheckExact(slots)) {
        PyErr_SetString(PyExc_TypeError, "ctrl_feedback_in: _fb_slots");
        goto done;
    }
    if (Py_TYPE(msg) != slot_type) learn_slots(Py_TYPE(msg));
    if ((fid = get(msg, A_ID)) == NULL) goto done;
    PyObject *slot = PyDict_GetItemWithError(slots, fid); /* borrowed */
    if (slot == NULL) {
        if (!PyErr_Occurred()) r = Py_None;
        goto done;
    }
    if (!fb_slot_ok(slot)) {
        PyErr_SetString(PyExc_TypeError, "ctrl_feedback_in: a feedback slot");
        goto done;
    }
    PyObject *i = PyTuple_GET_ITEM(slot, 0), *codec = PyTuple_GET_ITEM(slot, 1);
    PyObject *v = PyTuple_GET_ITEM(slot, 2), *ix = PyTuple_GET_ITEM(slot, 3);
    const int d = decode_into(codec, msg, v);
    if (d < 0) goto done;
    if (d == 0) {
        if (aadd_ll(node, &A_rx_errors, 1) == 0) r = Py_None;
        goto done;
    }
    if (ctrl_store(node, i, v, ix, args[2]) == 0) r = Py_None;
done:
    Py_XINCREF(r);
    Py_XDECREF(slots);
    Py_XDECREF(fid);
    return r;
}

/* ctrl_commands(cls, node, tau_cmd, enable, t_ns) -> list: ControllerNode.command_frames
 * after its length check (the caller's); an encode's error raises the node's StepError
 * (through ControllerNode._encode_failed) */
static PyObject *ctrl_commands(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "ctrl_commands(cls, node, tau_cmd, enable, t_ns)");
        return NULL;
    }
    PyObject *node = args[1], *slots = NULL, *counters = NULL, *out = NULL, *en = NULL;
    PyObject *ts = NULL, *r = NULL;
    const int enable = PyObject_IsTrue(args[3]);
    if (enable < 0) return NULL;
    if ((ts = seconds(args[4])) == NULL) goto done;
    if ((en = PyFloat_FromDouble(enable ? 1.0 : 0.0)) == NULL) goto done;
    if ((slots = aget(node, &A__cmd_slots)) == NULL) goto done;
    if ((counters = aget(node, &A__counter)) == NULL) goto done;
    if (!PyTuple_Check(slots)) {
        PyErr_SetString(PyExc_TypeError, "ctrl_commands: _cmd_slots");
        goto done;
    }
    if ((out = PyList_New(0)) == NULL) goto done;
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(slots); i++) {
        PyObject *slot = PyTuple_GET_ITEM(slots, i);
        if (!PyTuple_Check(slot) || PyTuple_GET_SIZE(slot) != 3 ||
            !PyTuple_Check(PyTuple_GET_ITEM(slot, 2)) ||
            PyTuple_GET_SIZE(PyTuple_GET_ITEM(slot, 2)) != 3) {
            PyErr_SetString(PyExc_TypeError, "ctrl_commands: a command slot");
            goto done;
        }
        PyObject *codec = PyTuple_GET_ITEM(slot, 0), *v = PyTuple_GET_ITEM(slot, 1);
        PyObject *ix = PyTuple_GET_ITEM(slot, 2), *pi, *tau, *c, *c1 = NULL, *data, *m;
        int rc = -1;
        if ((pi = PyLong_FromSsize_t(i)) == NULL) goto done;
        /* v[it] = tau_cmd[i]; v[ie] = en; c = counters[i]; v[ic] = c; counters[i] = c+1 & 15 */
        if ((tau = PyObject_GetItem(args[2], pi)) != NULL) {
            if (PyObject_SetItem(v, PyTuple_GET_ITEM(ix, 0), tau) == 0 &&
                PyObject_SetItem(v, PyTuple_GET_ITEM(ix, 1), en) == 0 &&
                (c = PyObject_GetItem(counters, pi)) != NULL) {
                const long long cv = as_ll(c);
                if (!(cv == -1 && PyErr_Occurred()) &&
                    PyObject_SetItem(v, PyTuple_GET_ITEM(ix, 2), c) == 0 &&
                    (c1 = PyLong_FromLongLong((cv + 1) & 15)) != NULL)
                    rc = PyObject_SetItem(counters, pi, c1);
                Py_DECREF(c);
                Py_XDECREF(c1);
            }
            Py_DECREF(tau);
        }
        Py_DECREF(pi);
        if (rc < 0) goto done;
        if ((data = codec_call(codec, &A_encode, &v, 1)) == NULL) {
            encode_failed(node, args[4]);
            goto done;
        }
        m = codec_message(args[0], ts, codec, data);
        Py_DECREF(data);
        if (m == NULL) goto done;
        rc = PyList_Append(out, m);
        Py_DECREF(m);
        if (rc < 0) goto done;
    }
    r = out;
    out = NULL;
done:
    Py_XDECREF(slots);
    Py_XDECREF(counters);
    Py_XDECREF(out);
    Py_XDECREF(en);
    Py_XDECREF(ts);
    return r;
}

/* feedback_step(cls, send, ctrl_node, drive_nodes, index, mech_y, elec_y, t_ns):
 * cosim/can_links.py NativeLink.begin_step after its babble: the main board's SYNC
 * (ControllerNode.sync_frame) and each drive's feedback frame (drive_feedback above) with
 * send(frame, t_ns); drive_nodes a tuple of (joint index, DriveNode), index the offsets
 * (q, qd in mech_y; tau, winding temperature in elec_y); a drive's encode error (a NaN)
 * raises its StepError, as in drive_feedback. */
static PyObject *feedback_step(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 8 || !PyTuple_Check(args[3]) || !PyTuple_Check(args[4]) ||
        PyTuple_GET_SIZE(args[4]) != 4) {
        PyErr_SetString(PyExc_TypeError, "feedback_step(cls, send, ctrl_node, drive_nodes, "
                                         "index: 4-tuple, mech_y, elec_y, t_ns)");
        return NULL;
    }
    PyObject *cls = args[0], *send = args[1], *ctrl = args[2], *nodes = args[3];
    PyObject *mech_y = args[5], *elec_y = args[6], *t_ns = args[7];
    Py_ssize_t ix[4];
    for (int k = 0; k < 4; k++)
        if ((ix[k] = PyLong_AsSsize_t(PyTuple_GET_ITEM(args[4], k))) == -1 && PyErr_Occurred())
            return NULL;
    /* the SYNC: _frame(t_ns / 1e9, self._sync_id, self._sync_ext, bytearray()) */
    PyObject *ts = seconds(t_ns), *sid = NULL, *sext = NULL, *empty = NULL, *m = NULL, *r;
    if (ts != NULL && (sid = aget(ctrl, &A__sync_id)) != NULL &&
        (sext = aget(ctrl, &A__sync_ext)) != NULL &&
        (empty = PyByteArray_FromStringAndSize(NULL, 0)) != NULL) {
        PyObject *a[5] = {cls, ts, sid, sext, empty};
        m = message(NULL, a, 5);
    }
    Py_XDECREF(ts);
    Py_XDECREF(sid);
    Py_XDECREF(sext);
    Py_XDECREF(empty);
    if (m == NULL) return NULL;
    PyObject *sa[2] = {m, t_ns};
    r = PyObject_Vectorcall(send, sa, 2, NULL);
    Py_DECREF(m);
    if (r == NULL) return NULL;
    Py_DECREF(r);
    for (Py_ssize_t j = 0; j < PyTuple_GET_SIZE(nodes); j++) {
        PyObject *e = PyTuple_GET_ITEM(nodes, j);
        if (!PyTuple_Check(e) || PyTuple_GET_SIZE(e) != 2) {
            PyErr_SetString(PyExc_TypeError, "feedback_step: drive_nodes");
            return NULL;
        }
        const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 0));
        if (i == -1 && PyErr_Occurred()) return NULL;
        PyObject *d = PyTuple_GET_ITEM(e, 1);
        PyObject *fa[7] = {cls, d, NULL, NULL, NULL, NULL, t_ns};
        fa[2] = PySequence_GetItem(mech_y, ix[0] + i);
        fa[3] = fa[2] ? PySequence_GetItem(mech_y, ix[1] + i) : NULL;
        fa[4] = fa[3] ? PySequence_GetItem(elec_y, ix[2] + i) : NULL;
        fa[5] = fa[4] ? PySequence_GetItem(elec_y, ix[3] + i) : NULL;
        m = fa[5] ? drive_feedback(NULL, fa, 7) : NULL;
        for (int k = 2; k < 6; k++) Py_XDECREF(fa[k]);
        if (m == NULL) return NULL;
        sa[0] = m;
        r = PyObject_Vectorcall(send, sa, 2, NULL);
        Py_DECREF(m);
        if (r == NULL) return NULL;
        Py_DECREF(r);
    }
    Py_RETURN_NONE;
}

/* drive_setpoints(drives, t_ns, timed_out, eu, offset) -> list: the master's drive loop
 * (cosim/master.py _drive_setpoints): per drive DriveNode.check_timeout(t_ns) (the index
 * goes into the returned list when its result differs from timed_out[i]: the master
 * reports the change) and eu[offset + i] = the DriveNode.tau_setpoint property. */
static PyObject *drive_setpoints(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 5 || !PyList_CheckExact(args[2]) || !PyList_CheckExact(args[3])) {
        PyErr_SetString(PyExc_TypeError,
                        "drive_setpoints(drives, t_ns, timed_out: list, eu: list, offset)");
        return NULL;
    }
    PyObject *drives = PySequence_Fast(args[0], "drive_setpoints: drives");
    if (drives == NULL) return NULL;
    PyObject *prev = args[2], *eu = args[3], *changed = PyList_New(0);
    const long long t = as_ll(args[1]);
    const Py_ssize_t off = PyLong_AsSsize_t(args[4]), n = PySequence_Fast_GET_SIZE(drives);
    if (changed == NULL || PyErr_Occurred()) goto fail;
    if (PyList_GET_SIZE(prev) < n || off < 0 || off + n > PyList_GET_SIZE(eu)) {
        PyErr_SetString(PyExc_IndexError, "drive_setpoints: timed_out / eu too short");
        goto fail;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *d = PySequence_Fast_GET_ITEM(drives, i), *to_obj, *v;
        if (drive_check_timeout(d, t) < 0 || (to_obj = aget(d, &A_timed_out)) == NULL) goto fail;
        const int ne = PyObject_RichCompareBool(to_obj, PyList_GET_ITEM(prev, i), Py_NE);
        const int to = ne < 0 ? -1 : PyObject_IsTrue(to_obj);
        Py_DECREF(to_obj);
        if (ne < 0 || to < 0) goto fail;
        if (ne) {
            PyObject *ix = PyLong_FromSsize_t(i);
            const int r = ix == NULL ? -1 : PyList_Append(changed, ix);
            Py_XDECREF(ix);
            if (r < 0) goto fail;
        }
        const int en = atruth(d, &A_enabled), fa = atruth(d, &A_fault);
        const int hold = atruth(d, &A_hold_on_timeout);
        if (en < 0 || fa < 0 || hold < 0) goto fail;
        if (en && !fa && (!to || hold)) v = aget(d, &A_tau_setpoint_received);
        else v = PyFloat_FromDouble(0.0);
        if (v == NULL || PyList_SetItem(eu, off + i, v) < 0) goto fail; /* steals v */
    }
    Py_DECREF(drives);
    return changed;
fail:
    Py_DECREF(drives);
    Py_XDECREF(changed);
    return NULL;
}

/* route(single, dispatch, broadcast, frames, delivery_ns) -> (broadcast, unrouted):
 * cosim/can_nodes.py CanRouter.deliver's loop -- per frame in order: its one receiver
 * (``single``), else each of its receivers (``dispatch``), else counted as a broadcast id
 * or as unrouted; returns the two counts for the router's counters. */
static PyObject *route(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 5 || !PyDict_CheckExact(args[0]) || !PyDict_CheckExact(args[1]) ||
        !PyAnySet_Check(args[2]) || !PyList_CheckExact(args[3]) || !PyList_CheckExact(args[4]) ||
        PyList_GET_SIZE(args[3]) != PyList_GET_SIZE(args[4])) {
        PyErr_SetString(PyExc_TypeError, "route(single: dict, dispatch: dict, broadcast: set, "
                                         "frames: list, delivery_ns: list of equal length)");
        return NULL;
    }
    PyObject *single = args[0], *dispatch = args[1], *bcast = args[2], *frames = args[3];
    PyObject *ns = args[4];
    long nb = 0, nu = 0;
    const Py_ssize_t n = PyList_GET_SIZE(frames);
    for (Py_ssize_t j = 0; j < n; j++) {
        PyObject *m = PyList_GET_ITEM(frames, j), *fid, *h, *hs = NULL;
        if (Py_TYPE(m) != slot_type) learn_slots(Py_TYPE(m));
        if ((fid = get(m, A_ID)) == NULL) return NULL;
        h = PyDict_GetItemWithError(single, fid); /* borrowed */
        if (h == NULL && !PyErr_Occurred()) hs = PyDict_GetItemWithError(dispatch, fid);
        if (h == NULL && hs == NULL) {
            const int b = PyErr_Occurred() ? -1 : PySet_Contains(bcast, fid);
            Py_DECREF(fid);
            if (b < 0) return NULL;
            if (b) nb++;
            else nu++;
            continue;
        }
        Py_DECREF(fid);
        PyObject *seq = h != NULL ? NULL : PySequence_Fast(hs, "route: handlers");
        if (h == NULL && seq == NULL) return NULL;
        const Py_ssize_t nh = h != NULL ? 1 : PySequence_Fast_GET_SIZE(seq);
        Py_INCREF(m);
        PyObject *a[2] = {m, PyList_GET_ITEM(ns, j)};
        Py_INCREF(a[1]);
        for (Py_ssize_t k = 0; k < nh; k++) {
            PyObject *f = h != NULL ? h : PySequence_Fast_GET_ITEM(seq, k);
            Py_INCREF(f);
            PyObject *r = PyObject_Vectorcall(f, a, 2, NULL);
            Py_DECREF(f);
            if (r == NULL) {
                Py_DECREF(a[1]);
                Py_DECREF(m);
                Py_XDECREF(seq);
                return NULL;
            }
            Py_DECREF(r);
        }
        Py_DECREF(a[1]);
        Py_DECREF(m);
        Py_XDECREF(seq);
    }
    return Py_BuildValue("(ll)", nb, nu);
}

/* advance_route(bus, t_ns, single, dispatch, broadcast) -> (frames, broadcast, unrouted) |
 * None: cosim/can_links.py NativeLink.advance when the fast bus's advance is a cache hit --
 * replay (above) and route (above) in one call; None, with nothing changed, when it is not
 * a hit (the Python advance runs). */
static PyObject *advance_route(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "advance_route(bus, t_ns, single, dispatch, broadcast)");
        return NULL;
    }
    PyObject *frames = replay(mod, args, 2), *ns, *counts;
    if (frames == NULL || frames == Py_None) return frames;
    if ((ns = aget(args[0], &A_delivered_ns)) == NULL) {
        Py_DECREF(frames);
        return NULL;
    }
    PyObject *ra[5] = {args[2], args[3], args[4], frames, ns};
    counts = route(mod, ra, 5);
    Py_DECREF(ns);
    if (counts == NULL) {
        Py_DECREF(frames);
        return NULL;
    }
    PyObject *r = PyTuple_Pack(3, frames, PyTuple_GET_ITEM(counts, 0), PyTuple_GET_ITEM(counts, 1));
    Py_DECREF(frames);
    Py_DECREF(counts);
    return r;
}

/* commands_step(cls, node, cmd, enable, t_ns, sends): cosim/can_links.py
 * NativeBoard.send_commands after ControllerNode.command_frames' length check: the command
 * frames (ctrl_commands above), each handed to its drive's bus send (``sends``, a tuple). */
static PyObject *commands_step(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 6 || !PyTuple_Check(args[5])) {
        PyErr_SetString(PyExc_TypeError, "commands_step(cls, node, cmd, enable, t_ns, sends)");
        return NULL;
    }
    PyObject *frames = ctrl_commands(mod, args, 5);
    if (frames == NULL) return NULL;
    const Py_ssize_t n = PyList_GET_SIZE(frames);
    if (n != PyTuple_GET_SIZE(args[5])) {
        Py_DECREF(frames);
        PyErr_SetString(PyExc_ValueError, "commands_step: one send per command frame");
        return NULL;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *a[2] = {PyList_GET_ITEM(frames, i), args[4]};
        PyObject *r = PyObject_Vectorcall(PyTuple_GET_ITEM(args[5], i), a, 2, NULL);
        if (r == NULL) {
            Py_DECREF(frames);
            return NULL;
        }
        Py_DECREF(r);
    }
    Py_DECREF(frames);
    Py_RETURN_NONE;
}

/* ---- Exchange: a step's DBC exchange on one fast bus, without Message objects ----
 *
 * Exchange(bus, router, ctrl, sync_id, index, feeds, cmds): the statements of one step's
 * CAN exchange on a NativeLink (cosim/can_links.py fast_exchange says when it applies: one
 * classic fast-mode bus, no fault injector, listeners, CAN log or /can topic, the plain C
 * nodes) as two calls:
 *   feedback(t_ns, t_limit, mech_y, elec_y) -> bool: NativeLink.begin_step at t_ns (the
 *       SYNC, each drive's feedback frame) and its advance to t_limit with the routing;
 *   commands(cmd, enable, t_ns, t_limit) -> bool: NativeBoard.send_commands at t_ns and the
 *       advance to t_limit.
 * Each builds its frames as C structs (same data, bits and pattern key as the python-can
 * Messages of the Python path) and, when the bus is idle with nothing batched and the
 * batch's pattern is cached (CanBus._patterns, mirrored in a C table: patterns are never
 * removed from it) and delivered by t_limit, replays it: the bus and pattern counts as
 * CanBus._advance_fast_py / replay (add_pattern), the nodes' state as drive_feedback,
 * ctrl_commands, ctrl_feedback_in and drive_command_in (the shared store functions), the
 * router's broadcast count.  No Message objects, no batch lists, no key tuple.  False when
 * not (a new pattern, a NaN to raise, a bus not idle ...): nothing changed but the drives'
 * command watchdogs, checked at t_ns as the Python path checks them again (idempotent), and
 * the caller runs the Python path.
 *
 * index: the offsets (q, qd in mech_y; tau, winding temperature in elec_y); feeds, per drive
 * in send order: (joint, drive, codec, values, idx5, frame_id, ci, ccodec, cvalues, cidx5) --
 * the drive's feedback Codec, _fb_values and _fb_idx, and the controller's slot for that
 * frame (ControllerNode._fb_slots: drive index, its C Codec, values, indices); cmds, per
 * ControllerNode._cmd_slots entry: (codec, values, idx3, frame_id, drive, dcodec, dvalues) --
 * the controller's command Codec, values and indices, and the receiving drive with its
 * command Codec and _cmd_values. */
#define XF 16 /* frames per batch */

typedef struct {
    unsigned long id;
    Py_ssize_t len;
    unsigned char d[8];
    uint64_t clamped; /* pack's saturations, counted at the commit */
} XFrame;

typedef struct {
    uint64_t hash;
    Py_ssize_t n3;
    long long *key;
    PyObject *p; /* the _Pattern (a strong reference) */
} XEntry;

typedef struct {
    PyObject *node, *values, *ci, *cvalues, *cix;
    Codec *codec, *ccodec;
    Py_ssize_t joint, idx[5];
    unsigned long id;
} XFeed;

typedef struct {
    PyObject *values, *drive, *dvalues;
    Codec *codec, *dcodec;
    Py_ssize_t idx[3];
    unsigned long id;
} XCmd;

typedef struct {
    PyObject_HEAD
    PyObject *bus, *router, *ctrl, *args; /* args keeps the borrowed pointers below alive */
    unsigned long sync_id;
    Py_ssize_t ix[4], nfb, ncmd;
    XFeed fb[XF - 1];
    XCmd cmd[XF];
    XEntry *table;
    size_t cap, used;
    long long hits, declined; /* calls done in C / left to the Python path */
} Exchange;

ATTR(broadcast);

static int exchange_traverse(Exchange *self, visitproc visit, void *arg)
{
    Py_VISIT(Py_TYPE(self));
    Py_VISIT(self->bus);
    Py_VISIT(self->router);
    Py_VISIT(self->ctrl);
    Py_VISIT(self->args);
    for (size_t i = 0; i < self->cap; i++) Py_VISIT(self->table[i].p);
    return 0;
}

static int exchange_clear(Exchange *self)
{
    for (size_t i = 0; i < self->cap; i++)
        if (self->table[i].p != NULL) {
            Py_CLEAR(self->table[i].p);
            PyMem_Free(self->table[i].key);
        }
    self->used = 0;
    Py_CLEAR(self->bus);
    Py_CLEAR(self->router);
    Py_CLEAR(self->ctrl);
    Py_CLEAR(self->args); /* the calls refuse from here on */
    return 0;
}

static void exchange_dealloc(Exchange *self)
{
    PyTypeObject *tp = Py_TYPE(self);
    PyObject_GC_UnTrack(self);
    exchange_clear(self);
    PyMem_Free(self->table);
    tp->tp_free((PyObject *)self);
    Py_DECREF(tp);
}

/* the calls' precondition: initialised (and not cleared by the garbage collector), four
 * arguments (usage: the call's signature for the error) */
static int exchange_call_ok(Exchange *self, Py_ssize_t nargs, const char *usage)
{
    if (self->args == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Exchange: not initialised");
        return 0;
    }
    if (nargs == 4) return 1;
    PyErr_SetString(PyExc_TypeError, usage);
    return 0;
}

/* item k of tuple t as an index into a list of at least n items, else -1 (TypeError set) */
static Py_ssize_t index_in(PyObject *t, Py_ssize_t k, Py_ssize_t n)
{
    const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(t, k));
    if (i >= 0 && i < n) return i;
    if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "Exchange: an index out of range");
    return -1;
}

static Codec *codec_of(PyObject *o, PyObject *values)
{
    if (Py_TYPE(o) != codec_type || !PyList_CheckExact(values) ||
        PyList_GET_SIZE(values) < ((Codec *)o)->n) {
        PyErr_SetString(PyExc_TypeError, "Exchange: a C Codec with its values list");
        return NULL;
    }
    return (Codec *)o;
}

static int frame_id_of(PyObject *o, unsigned long *id)
{
    *id = PyLong_AsUnsignedLong(o);
    if (PyErr_Occurred() || *id >= (1ul << 11)) {
        PyErr_Clear();
        PyErr_SetString(PyExc_ValueError, "Exchange: standard frame ids only");
        return -1;
    }
    return 0;
}

static int exchange_init(Exchange *self, PyObject *args, PyObject *kw)
{
    PyObject *bus, *router, *ctrl, *sid, *index, *feeds, *cmds;
    if (kw != NULL || !PyArg_ParseTuple(args, "OOOOO!O!O!", &bus, &router, &ctrl, &sid,
                                        &PyTuple_Type, &index, &PyTuple_Type, &feeds,
                                        &PyTuple_Type, &cmds))
        return -1;
    if (self->args != NULL) {
        PyErr_SetString(PyExc_TypeError, "Exchange: initialised once");
        return -1;
    }
    if (PyTuple_GET_SIZE(index) != 4 || PyTuple_GET_SIZE(feeds) > XF - 1 ||
        PyTuple_GET_SIZE(cmds) > XF || PyTuple_GET_SIZE(cmds) == 0) {
        PyErr_SetString(PyExc_ValueError, "Exchange: 4 offsets, <= 15 feeds, 1..16 commands");
        return -1;
    }
    if (frame_id_of(sid, &self->sync_id) < 0) return -1;
    for (int k = 0; k < 4; k++)
        if ((self->ix[k] = index_in(index, k, PY_SSIZE_T_MAX)) < 0) return -1;
    self->nfb = PyTuple_GET_SIZE(feeds);
    for (Py_ssize_t j = 0; j < self->nfb; j++) {
        PyObject *e = PyTuple_GET_ITEM(feeds, j);
        XFeed *f = &self->fb[j];
        if (!tuple_of(e, 10) || !tuple_of(PyTuple_GET_ITEM(e, 4), 5) ||
            !tuple_of(PyTuple_GET_ITEM(e, 9), 5)) {
            PyErr_SetString(PyExc_TypeError, "Exchange: a feed");
            return -1;
        }
        f->node = PyTuple_GET_ITEM(e, 1);
        f->values = PyTuple_GET_ITEM(e, 3);
        f->ci = PyTuple_GET_ITEM(e, 6);
        f->cvalues = PyTuple_GET_ITEM(e, 8);
        f->cix = PyTuple_GET_ITEM(e, 9);
        if ((f->joint = index_in(e, 0, PY_SSIZE_T_MAX)) < 0 ||
            (f->codec = codec_of(PyTuple_GET_ITEM(e, 2), f->values)) == NULL ||
            (f->ccodec = codec_of(PyTuple_GET_ITEM(e, 7), f->cvalues)) == NULL ||
            frame_id_of(PyTuple_GET_ITEM(e, 5), &f->id) < 0)
            return -1;
        for (int k = 0; k < 5; k++)
            if ((f->idx[k] = index_in(PyTuple_GET_ITEM(e, 4), k, f->codec->n)) < 0 ||
                index_in(f->cix, k, f->ccodec->n) < 0)
                return -1;
    }
    self->ncmd = PyTuple_GET_SIZE(cmds);
    for (Py_ssize_t k = 0; k < self->ncmd; k++) {
        PyObject *e = PyTuple_GET_ITEM(cmds, k);
        XCmd *c = &self->cmd[k];
        if (!tuple_of(e, 7) || !tuple_of(PyTuple_GET_ITEM(e, 2), 3)) {
            PyErr_SetString(PyExc_TypeError, "Exchange: a command");
            return -1;
        }
        c->values = PyTuple_GET_ITEM(e, 1);
        c->drive = PyTuple_GET_ITEM(e, 4);
        c->dvalues = PyTuple_GET_ITEM(e, 6);
        if ((c->codec = codec_of(PyTuple_GET_ITEM(e, 0), c->values)) == NULL ||
            (c->dcodec = codec_of(PyTuple_GET_ITEM(e, 5), c->dvalues)) == NULL ||
            frame_id_of(PyTuple_GET_ITEM(e, 3), &c->id) < 0)
            return -1;
        for (int q = 0; q < 3; q++)
            if ((c->idx[q] = index_in(PyTuple_GET_ITEM(e, 2), q, c->codec->n)) < 0) return -1;
    }
    PyMem_Free(self->table); /* (cleared by the collector: its entries are free) */
    self->cap = 64;
    if ((self->table = PyMem_Calloc(self->cap, sizeof(XEntry))) == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    Py_INCREF(bus), Py_INCREF(router), Py_INCREF(ctrl), Py_INCREF(args);
    self->bus = bus, self->router = router, self->ctrl = ctrl, self->args = args;
    return 0;
}

static uint64_t key_hash(const long long *key, Py_ssize_t n3)
{
    uint64_t h = 0x9e3779b97f4a7c15ull ^ (uint64_t)n3;
    for (Py_ssize_t i = 0; i < n3; i++) {
        h ^= (uint64_t)key[i];
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 32;
    }
    return h;
}

static int table_put(Exchange *self, uint64_t h, const long long *key, Py_ssize_t n3, PyObject *p)
{
    if (2 * (self->used + 1) > self->cap) { /* grow: rehash into twice the slots */
        const size_t cap = 2 * self->cap;
        XEntry *t = PyMem_Calloc(cap, sizeof(XEntry));
        if (t == NULL) return -1;
        for (size_t i = 0; i < self->cap; i++)
            if (self->table[i].p != NULL) {
                size_t j = self->table[i].hash & (cap - 1);
                while (t[j].p != NULL) j = (j + 1) & (cap - 1);
                t[j] = self->table[i];
            }
        PyMem_Free(self->table);
        self->table = t;
        self->cap = cap;
    }
    long long *k = PyMem_Malloc(n3 * sizeof(long long));
    if (k == NULL) return -1;
    memcpy(k, key, n3 * sizeof(long long));
    size_t j = h & (self->cap - 1);
    while (self->table[j].p != NULL) j = (j + 1) & (self->cap - 1);
    Py_INCREF(p);
    self->table[j] = (XEntry){h, n3, k, p};
    self->used++;
    return 0;
}

/* the bus's pattern for key (a borrowed reference), NULL when it has none (or an error) */
static PyObject *find_pattern(Exchange *self, const long long *key, Py_ssize_t n3)
{
    const uint64_t h = key_hash(key, n3);
    for (size_t j = h & (self->cap - 1); self->table[j].p != NULL; j = (j + 1) & (self->cap - 1)) {
        const XEntry *e = &self->table[j];
        if (e->hash == h && e->n3 == n3 && !memcmp(e->key, key, n3 * sizeof(long long)))
            return e->p;
    }
    /* not mirrored yet: the bus's dict (the tuple CanBus._advance_fast_py looks up) */
    PyObject *pk = PyTuple_New(n3), *patterns, *p = NULL;
    if (pk == NULL) return NULL;
    for (Py_ssize_t i = 0; i < n3; i++) {
        PyObject *x = PyLong_FromLongLong(key[i]);
        if (x == NULL) {
            Py_DECREF(pk);
            return NULL;
        }
        PyTuple_SET_ITEM(pk, i, x);
    }
    if ((patterns = aget(self->bus, &A__patterns)) != NULL) {
        if (PyDict_CheckExact(patterns)) p = PyDict_GetItemWithError(patterns, pk);
        if (p != NULL && table_put(self, h, key, n3, p) < 0) p = NULL;
        Py_DECREF(patterns);
    }
    Py_DECREF(pk);
    return p;
}

/* 1 when the bus takes a batch sent at t on the fast path up to lim: idle, nothing batched,
 * no listeners, the batch time (Batch.now) the bus time, now <= t <= lim; *now the bus
 * time.  0 when not, -1 on an error. */
static int bus_ready(Exchange *self, long long t, long long lim, long long *now)
{
    PyObject *bus = self->bus, *v;
    int ok = 1, r = 1;
    *now = aget_ll(bus, &A__now_ns, &ok);
    if (!ok) return -1;
    if (t < *now || lim < t) return 0;
    Attr *lists[3] = {&A__batch_msgs, &A__batch_key, &A_listeners};
    for (int k = 0; k < 3 && r == 1; k++) {
        if ((v = aget(bus, lists[k])) == NULL) return -1;
        r = PyList_CheckExact(v) && PyList_GET_SIZE(v) == 0;
        Py_DECREF(v);
    }
    if (r == 1) {
        if ((v = aget(bus, &A__idle)) == NULL) return -1;
        r = v == Py_True;
        Py_DECREF(v);
    }
    if (r == 1) {
        if ((v = aget(bus, &A__batch)) == NULL) return -1;
        r = Py_TYPE(v) == batch_type && ((Batch *)v)->now == *now;
        Py_DECREF(v);
    }
    return r;
}

/* The batch fr[0..n) sent at t on the ready bus: its cached pattern, delivered by lim, with
 * the order and ends tuples (new references) -- 1, or 0 when there is none (nothing
 * changed), -1 on an error. */
static int lookup(Exchange *self, const XFrame *fr, Py_ssize_t n, long long t, long long now,
                  long long lim, PyObject **p, long long *last, PyObject **order,
                  PyObject **ends)
{
    long long key[3 * XF];
    for (Py_ssize_t k = 0; k < n; k++) { /* CanBus._send_fast's pattern entry */
        key[3 * k] = t - now;
        key[3 * k + 1] = (long long)fr[k].id << 21;
        key[3 * k + 2] = classic_bits(fr[k].id, 0, fr[k].d, fr[k].len);
    }
    *p = find_pattern(self, key, 3 * n);
    if (*p == NULL) return PyErr_Occurred() ? -1 : 0;
    return pattern_usable(*p, now, lim, n, last, order, ends);
}

/* the replay's bus side (apply without the Messages): the bus advanced to lim_obj, the
 * pattern counted, delivered_ns; returns the delivery times (a new list) or NULL */
static PyObject *replay_counts(Exchange *self, PyObject *lim_obj, long long now, PyObject *p,
                               long long last, PyObject *ends)
{
    const Py_ssize_t n = PyTuple_GET_SIZE(ends);
    PyObject *out_ns;
    if (bus_to(self->bus, lim_obj) < 0 || (out_ns = PyList_New(n)) == NULL) return NULL;
    for (Py_ssize_t j = 0; j < n; j++) {
        PyObject *e = PyLong_FromLongLong(now + as_ll(PyTuple_GET_ITEM(ends, j)));
        if (e == NULL) {
            Py_DECREF(out_ns);
            return NULL;
        }
        PyList_SET_ITEM(out_ns, j, e);
    }
    if (add_pattern(self->bus, p, now, last) < 0 || aset(self->bus, &A_delivered_ns, out_ns) < 0) {
        Py_DECREF(out_ns);
        return NULL;
    }
    return out_ns;
}

/* the doubles of a values list (pack's input); -1 when an item is not a number (cleared) */
static int doubles(PyObject *values, Py_ssize_t n, double *v)
{
    for (Py_ssize_t i = 0; i < n; i++) {
        v[i] = PyFloat_AsDouble(PyList_GET_ITEM(values, i));
        if (v[i] == -1.0 && PyErr_Occurred()) {
            PyErr_Clear();
            return -1;
        }
    }
    return 0;
}

/* codec.decode(d, values) then store(...): a decode error counts in node.rx_errors */
static int receive(Codec *codec, const XFrame *f, PyObject *values, PyObject *node)
{
    if (decode_raw(codec, f->d, f->len, values) == 0) return 1;
    if (!PyErr_ExceptionMatches(PyExc_ValueError)) return -1;
    PyErr_Clear();
    return aadd_ll(node, &A_rx_errors, 1) < 0 ? -1 : 0;
}

/* a call's result: 1 done in C (True), 0 declined (False), -1 an error (NULL); counted */
static PyObject *outcome(Exchange *self, int res)
{
    if (res < 0) return NULL;
    if (res) self->hits++;
    else self->declined++;
    return Py_NewRef(res ? Py_True : Py_False);
}

static PyObject *exchange_feedback(Exchange *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (!exchange_call_ok(self, nargs, "feedback(t_ns, t_limit, mech_y, elec_y)")) return NULL;
    XFrame fr[XF];
    PyObject *vals[XF - 1][5] = {{NULL}}, *p, *order = NULL, *ends = NULL, *out_ns = NULL;
    PyObject *result;
    int res = -1; /* 1 done, 0 declined, -1 an error */
    long long now, last;
    const long long t = as_ll(args[0]), lim = as_ll(args[1]);
    if (PyErr_Occurred()) return NULL;
    int r = bus_ready(self, t, lim, &now);
    if (r < 0) goto done;
    if (r == 0) goto bail;
    fr[0].id = self->sync_id; /* the SYNC: no data */
    fr[0].len = 0;
    fr[0].clamped = 0;
    for (Py_ssize_t j = 0; j < self->nfb; j++) { /* drive_feedback's frame, not yet stored */
        XFeed *f = &self->fb[j];
        double v[64];
        if (drive_check_timeout(f->node, t) < 0) goto done; /* idempotent at t */
        const int en = atruth(f->node, &A_enabled), fa = atruth(f->node, &A_fault),
                  to = atruth(f->node, &A_timed_out);
        if (en < 0 || fa < 0 || to < 0) goto done;
        const long st = (en ? 0x01 : 0) | (fa ? 0x02 : 0) | (to ? 0x04 : 0);
        PyObject *src[4] = {args[2], args[2], args[3], args[3]};
        for (int k = 0; k < 4; k++)
            if ((vals[j][k] = PySequence_GetItem(src[k], self->ix[k] + f->joint)) == NULL)
                goto done;
        if ((vals[j][4] = PyLong_FromLong(st)) == NULL) goto done;
        if (doubles(f->values, f->codec->n, v) < 0) goto bail;
        for (int k = 0; k < 5; k++) {
            v[f->idx[k]] = PyFloat_AsDouble(vals[j][k]);
            if (v[f->idx[k]] == -1.0 && PyErr_Occurred()) {
                PyErr_Clear();
                goto bail;
            }
        }
        if (pack(f->codec, v, fr[j + 1].d, &fr[j + 1].clamped) >= 0) goto bail; /* a NaN */
        fr[j + 1].id = f->id;
        fr[j + 1].len = f->codec->length;
    }
    r = lookup(self, fr, 1 + self->nfb, t, now, lim, &p, &last, &order, &ends);
    if (r < 0) goto done;
    if (r == 0) goto bail;
    /* the hit: from here on the nodes and the bus change */
    for (Py_ssize_t j = 0; j < self->nfb; j++) {
        XFeed *f = &self->fb[j];
        if (count_clamped(f->codec, fr[j + 1].clamped) < 0) goto done;
        for (int k = 0; k < 5; k++) /* v[idx] = q, qd, tau, winding temperature, status */
            if (PyList_SetItem(f->values, f->idx[k], Py_NewRef(vals[j][k])) < 0) goto done;
    }
    if ((out_ns = replay_counts(self, args[1], now, p, last, ends)) == NULL) goto done;
    long nb = 0;
    for (Py_ssize_t j = 0; j < PyTuple_GET_SIZE(order); j++) { /* route, in delivery order */
        const Py_ssize_t k = PyLong_AsSsize_t(PyTuple_GET_ITEM(order, j));
        if (k == 0) { /* the SYNC: a broadcast id */
            nb++;
            continue;
        }
        XFeed *f = &self->fb[k - 1];
        const int d = receive(f->ccodec, &fr[k], f->cvalues, self->ctrl);
        PyObject *t_j = PyList_GET_ITEM(out_ns, j); /* its delivery time */
        if (d < 0 || (d && ctrl_store(self->ctrl, f->ci, f->cvalues, f->cix, t_j) < 0)) goto done;
    }
    if (nb && aadd_ll(self->router, &A_broadcast, nb) < 0) goto done;
    res = 1;
    goto done;
bail:
    res = 0;
done:
    result = outcome(self, res);
    for (Py_ssize_t j = 0; j < XF - 1; j++)
        for (int k = 0; k < 5; k++) Py_XDECREF(vals[j][k]);
    Py_XDECREF(order);
    Py_XDECREF(ends);
    Py_XDECREF(out_ns);
    return result;
}

static PyObject *exchange_commands(Exchange *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (!exchange_call_ok(self, nargs, "commands(cmd, enable, t_ns, t_limit)")) return NULL;
    XFrame fr[XF];
    PyObject *seq = NULL, *counters = NULL, *en = NULL, *p, *order = NULL, *ends = NULL;
    PyObject *out_ns = NULL, *result;
    int res = -1; /* 1 done, 0 declined, -1 an error */
    long long now, last, cv[XF];
    const int enable = PyObject_IsTrue(args[1]);
    const long long t = as_ll(args[2]), lim = as_ll(args[3]);
    if (enable < 0 || PyErr_Occurred()) return NULL;
    int r = bus_ready(self, t, lim, &now);
    if (r < 0) goto done;
    if (r == 0) goto bail;
    if ((seq = PySequence_Fast(args[0], "commands: cmd")) == NULL) goto done;
    if ((counters = aget(self->ctrl, &A__counter)) == NULL) goto done;
    if (PySequence_Fast_GET_SIZE(seq) != self->ncmd || !PyList_CheckExact(counters) ||
        PyList_GET_SIZE(counters) < self->ncmd)
        goto bail; /* the Python path raises its error */
    for (Py_ssize_t k = 0; k < self->ncmd; k++) { /* ctrl_commands' frame, not yet stored */
        XCmd *c = &self->cmd[k];
        double v[64];
        cv[k] = as_ll(PyList_GET_ITEM(counters, k));
        if (cv[k] == -1 && PyErr_Occurred()) {
            PyErr_Clear();
            goto bail;
        }
        if (doubles(c->values, c->codec->n, v) < 0) goto bail;
        v[c->idx[0]] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, k));
        if (v[c->idx[0]] == -1.0 && PyErr_Occurred()) {
            PyErr_Clear();
            goto bail;
        }
        v[c->idx[1]] = enable ? 1.0 : 0.0;
        v[c->idx[2]] = (double)cv[k];
        if (pack(c->codec, v, fr[k].d, &fr[k].clamped) >= 0) goto bail; /* a NaN */
        fr[k].id = c->id;
        fr[k].len = c->codec->length;
    }
    r = lookup(self, fr, self->ncmd, t, now, lim, &p, &last, &order, &ends);
    if (r < 0) goto done;
    if (r == 0) goto bail;
    /* the hit: from here on the nodes and the bus change */
    if ((en = PyFloat_FromDouble(enable ? 1.0 : 0.0)) == NULL) goto done;
    for (Py_ssize_t k = 0; k < self->ncmd; k++) {
        XCmd *c = &self->cmd[k];
        /* v[it] = tau_cmd[k]; v[ie] = en; v[ic] = counters[k]; counters[k] = c + 1 & 15 */
        if (count_clamped(c->codec, fr[k].clamped) < 0 ||
            PyList_SetItem(c->values, c->idx[0], Py_NewRef(PySequence_Fast_GET_ITEM(seq, k))) < 0 ||
            PyList_SetItem(c->values, c->idx[1], Py_NewRef(en)) < 0 ||
            PyList_SetItem(c->values, c->idx[2], Py_NewRef(PyList_GET_ITEM(counters, k))) < 0)
            goto done;
        PyObject *c1 = PyLong_FromLongLong((cv[k] + 1) & 15);
        if (c1 == NULL || PyList_SetItem(counters, k, c1) < 0) goto done; /* steals c1 */
    }
    if ((out_ns = replay_counts(self, args[3], now, p, last, ends)) == NULL) goto done;
    for (Py_ssize_t j = 0; j < PyTuple_GET_SIZE(order); j++) { /* route, in delivery order */
        XCmd *c = &self->cmd[PyLong_AsSsize_t(PyTuple_GET_ITEM(order, j))];
        const int d = receive(c->dcodec, &fr[c - self->cmd], c->dvalues, c->drive);
        if (d < 0 || (d && drive_store(c->drive, c->dvalues, PyList_GET_ITEM(out_ns, j)) < 0))
            goto done;
    }
    res = 1;
    goto done;
bail:
    res = 0;
done:
    result = outcome(self, res);
    Py_XDECREF(seq);
    Py_XDECREF(counters);
    Py_XDECREF(en);
    Py_XDECREF(order);
    Py_XDECREF(ends);
    Py_XDECREF(out_ns);
    return result;
}

static PyObject *exchange_patterns(Exchange *self, void *closure)
{
    (void)closure;
    return PyLong_FromSize_t(self->used);
}

static PyMethodDef exchange_methods[] = {
    {"feedback", (PyCFunction)(void (*)(void))exchange_feedback, METH_FASTCALL,
     "feedback(t_ns, t_limit, mech_y, elec_y) -> bool: SYNC + feedback sent and delivered"},
    {"commands", (PyCFunction)(void (*)(void))exchange_commands, METH_FASTCALL,
     "commands(cmd, enable, t_ns, t_limit) -> bool: the commands sent and delivered"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef exchange_getset[] = {
    {"patterns", (getter)exchange_patterns, NULL, "patterns mirrored in the C table", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyMemberDef exchange_members[] = {
    {"hits", T_LONGLONG, offsetof(Exchange, hits), READONLY, "calls done in C"},
    {"declined", T_LONGLONG, offsetof(Exchange, declined), READONLY,
     "calls left to the Python path"},
    {NULL, 0, 0, 0, NULL}};

static PyType_Slot exchange_slots[] = {
    {Py_tp_init, exchange_init},       {Py_tp_dealloc, exchange_dealloc},
    {Py_tp_traverse, exchange_traverse}, {Py_tp_clear, exchange_clear},
    {Py_tp_methods, exchange_methods}, {Py_tp_getset, exchange_getset},
    {Py_tp_members, exchange_members},
    {Py_tp_new, PyType_GenericNew},    {0, NULL}};

static PyType_Spec exchange_spec = {"_can_frames.Exchange", sizeof(Exchange), 0,
                                    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC, exchange_slots};

static PyMethodDef methods[] = {
    {"schedule", (PyCFunction)(void (*)(void))schedule, METH_FASTCALL,
     "the exact schedule of a batch on an idle bus (see the source)"},
    {"message", (PyCFunction)(void (*)(void))message, METH_FASTCALL,
     "a python-can Message for a data frame (see the source)"},
    {"msg_bits", (PyCFunction)msg_bits, METH_O, "bits of a frame (see the module source)"},
    {"push", (PyCFunction)(void (*)(void))push, METH_FASTCALL, "the fast mode's send"},
    {"route", (PyCFunction)(void (*)(void))route, METH_FASTCALL,
     "CanRouter.deliver's loop (see the source)"},
    {"replay", (PyCFunction)(void (*)(void))replay, METH_FASTCALL,
     "the fast mode's cache hit (see the source)"},
    {"apply_pattern", (PyCFunction)(void (*)(void))apply_pattern, METH_FASTCALL,
     "the fast mode's replay of a pattern the Python path found or made (see the source)"},
    {"pattern_stats", (PyCFunction)(void (*)(void))pattern_stats, METH_FASTCALL,
     "_Pattern's latency statistics (see the source)"},
    {"drive_feedback", (PyCFunction)(void (*)(void))drive_feedback, METH_FASTCALL,
     "DriveNode.feedback_frame"},
    {"drive_command_in", (PyCFunction)(void (*)(void))drive_command_in, METH_FASTCALL,
     "DriveNode.on_frame"},
    {"ctrl_feedback_in", (PyCFunction)(void (*)(void))ctrl_feedback_in, METH_FASTCALL,
     "ControllerNode.on_frame"},
    {"advance_route", (PyCFunction)(void (*)(void))advance_route, METH_FASTCALL,
     "NativeLink.advance on a cache hit (see the source)"},
    {"commands_step", (PyCFunction)(void (*)(void))commands_step, METH_FASTCALL,
     "NativeBoard.send_commands after the length check (see the source)"},
    {"drive_setpoints", (PyCFunction)(void (*)(void))drive_setpoints, METH_FASTCALL,
     "the master's drive loop (see the source)"},
    {"feedback_step", (PyCFunction)(void (*)(void))feedback_step, METH_FASTCALL,
     "NativeLink.begin_step after the babble (see the source)"},
    {"ctrl_commands", (PyCFunction)(void (*)(void))ctrl_commands, METH_FASTCALL,
     "ControllerNode.command_frames after its length check"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_can_frames", NULL, -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__can_frames(void)
{
    PyObject *m, *batch, *codec, *exchange;
    s_id = PyUnicode_InternFromString("arbitration_id");
    s_data = PyUnicode_InternFromString("data");
    s_ext = PyUnicode_InternFromString("is_extended_id");
    s_rtr = PyUnicode_InternFromString("is_remote_frame");
    s_err = PyUnicode_InternFromString("is_error_frame");
    s_fd = PyUnicode_InternFromString("is_fd");
    s_brs = PyUnicode_InternFromString("bitrate_switch");
    if (!s_id || !s_data || !s_ext || !s_rtr || !s_err || !s_fd || !s_brs) return NULL;
    if (intern_attrs() < 0 || intern_attr(&A_broadcast) < 0) return NULL;
    init_tables();
    m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    batch = PyType_FromSpec(&batch_spec);
    if (batch == NULL || PyModule_AddObject(m, "Batch", batch) < 0) {
        Py_XDECREF(batch);
        Py_DECREF(m);
        return NULL;
    }
    batch_type = (PyTypeObject *)batch;
    codec = PyType_FromSpec(&codec_spec);
    if (codec == NULL || PyModule_AddObject(m, "Codec", codec) < 0) {
        Py_XDECREF(codec);
        Py_DECREF(m);
        return NULL;
    }
    codec_type = (PyTypeObject *)codec;
    exchange = PyType_FromSpec(&exchange_spec);
    if (exchange == NULL || PyModule_AddObject(m, "Exchange", exchange) < 0) {
        Py_XDECREF(exchange);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
