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
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>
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

static PyObject *batch_send(Batch *self, PyObject *const *args, Py_ssize_t nargs)
{
    long long t;
    PyObject *off, *r, *fw[2];
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "send(msg, t_ns)");
        return NULL;
    }
    t = PyLong_AsLongLong(args[1]);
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
    if (length < 0 || length > 8 || PyList_GET_SIZE(sat) != n || PyTuple_GET_SIZE(names) != n) {
        PyErr_SetString(PyExc_ValueError, "Codec: length 0..8, one saturation and name per spec");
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

static PyObject *codec_encode(Codec *self, PyObject *values)
{
    uint64_t x = 0;
    unsigned char out[8];
    PyObject *seq = PySequence_Fast(values, "encode: values must be a sequence");
    if (seq == NULL) return NULL;
    if (PySequence_Fast_GET_SIZE(seq) < self->n) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_IndexError, "encode: fewer values than signals");
        return NULL;
    }
    for (Py_ssize_t i = 0; i < self->n; i++) {
        const Sig *g = &self->sig[i];
        double v = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
        if (v == -1.0 && PyErr_Occurred()) {
            Py_DECREF(seq);
            return NULL;
        }
        if (!(g->lo <= v && v <= g->hi)) { /* out of range or NaN (rare) */
            if (v > g->hi) v = g->hi;
            else if (v < g->lo) v = g->lo;
            else {
                Py_DECREF(seq);
                PyErr_Format(PyExc_ValueError, "%U.%U is NaN", self->message,
                             PyTuple_GET_ITEM(self->names, i));
                return NULL;
            }
            if (count_saturation(self, i) < 0) {
                Py_DECREF(seq);
                return NULL;
            }
        }
        x |= ((uint64_t)(int64_t)nearbyint((v - g->offset) / g->scale) & g->mask) << g->start;
    }
    Py_DECREF(seq);
    for (Py_ssize_t k = 0; k < self->length; k++) out[k] = (unsigned char)(x >> (8 * k));
    return PyByteArray_FromStringAndSize((const char *)out, self->length);
}

static PyObject *codec_decode(Codec *self, PyObject *const *args, Py_ssize_t nargs)
{
    Py_buffer view;
    uint64_t x = 0;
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
    if (view.len != self->length) {
        PyErr_Format(PyExc_ValueError, "%U: %zd data bytes, the DBC says %zd", self->message,
                     view.len, self->length);
        PyBuffer_Release(&view);
        return NULL;
    }
    for (Py_ssize_t k = 0; k < view.len; k++) x |= (uint64_t)((unsigned char *)view.buf)[k] << (8 * k);
    PyBuffer_Release(&view);
    for (Py_ssize_t i = 0; i < self->n; i++) {
        const Sig *g = &self->sig[i];
        uint64_t r = (x >> g->start) & g->mask;
        int64_t s = (int64_t)r;
        PyObject *f;
        if (r & g->sign_bit) s = (int64_t)r - (int64_t)(g->sign_bit << 1);
        f = PyFloat_FromDouble((double)s * g->scale + g->offset);
        if (f == NULL) return NULL;
        PyList_SetItem(out, i, f); /* steals f */
    }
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
    const long long limit = PyLong_AsLongLong(args[1]), bit_ns = PyLong_AsLongLong(args[2]);
    const long long rate = PyLong_AsLongLong(args[3]), drate = PyLong_AsLongLong(args[4]);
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
        t[i] = PyLong_AsLongLong(PyList_GET_ITEM(key, 3 * i));
        k[i] = PyLong_AsUnsignedLongLong(PyList_GET_ITEM(key, 3 * i + 1));
        if (PyTuple_Check(b) && PyTuple_GET_SIZE(b) == 2) { /* CAN FD: nominal, data */
            const long long nb = PyLong_AsLongLong(PyTuple_GET_ITEM(b, 0));
            const long long db = PyLong_AsLongLong(PyTuple_GET_ITEM(b, 1));
            bits[i] = nb + db;
            d[i] = dur_ns(nb, bit_ns, rate) + dur_ns(db, 0, drate);
        } else {
            bits[i] = PyLong_AsLongLong(b);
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

static PyMethodDef methods[] = {
    {"schedule", (PyCFunction)(void (*)(void))schedule, METH_FASTCALL,
     "the exact schedule of a batch on an idle bus (see the source)"},
    {"message", (PyCFunction)(void (*)(void))message, METH_FASTCALL,
     "a python-can Message for a data frame (see the source)"},
    {"msg_bits", (PyCFunction)msg_bits, METH_O, "bits of a frame (see the module source)"},
    {"push", (PyCFunction)(void (*)(void))push, METH_FASTCALL, "the fast mode's send"},
    {"route", (PyCFunction)(void (*)(void))route, METH_FASTCALL,
     "CanRouter.deliver's loop (see the source)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_can_frames", NULL, -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__can_frames(void)
{
    PyObject *m, *batch, *codec;
    s_id = PyUnicode_InternFromString("arbitration_id");
    s_data = PyUnicode_InternFromString("data");
    s_ext = PyUnicode_InternFromString("is_extended_id");
    s_rtr = PyUnicode_InternFromString("is_remote_frame");
    s_err = PyUnicode_InternFromString("is_error_frame");
    s_fd = PyUnicode_InternFromString("is_fd");
    s_brs = PyUnicode_InternFromString("bitrate_switch");
    if (!s_id || !s_data || !s_ext || !s_rtr || !s_err || !s_fd || !s_brs) return NULL;
    init_tables();
    m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    batch = PyType_FromSpec(&batch_spec);
    if (batch == NULL || PyModule_AddObject(m, "Batch", batch) < 0) {
        Py_XDECREF(batch);
        Py_DECREF(m);
        return NULL;
    }
    codec = PyType_FromSpec(&codec_spec);
    if (codec == NULL || PyModule_AddObject(m, "Codec", codec) < 0) {
        Py_XDECREF(codec);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
