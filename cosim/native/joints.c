/*
 * _joints: the per-joint loops of electrical/system.py ElectricalSystem.step for rigid
 * gears, a CPython extension (the C twin of the written-out Python hot path: same
 * expressions in the same order, so the same doubles; tests/electrical/test_joints_native.py).
 *
 *   Joints(act, upd, lists, y_index, p_base_W, h_s, events)
 *     act, upd: ElectricalSystem._act and ._upd (the part constants and the ZOH factors for
 *         h_s; the state objects they hold -- thermal network, drive, gear average -- stay
 *         the owners of the state: read and written here by attribute);
 *     lists: (i, tau, wm, p_motor, p_mech, p_cu, p_fr, limited), the system's per-joint
 *         lists, filled by actuators();
 *     y_index: (y, vectors, joint) -- the output list, the (start, end) slices of the six
 *         per-joint vectors (_k_vectors) and the six per-joint output offsets (_k_joint);
 *     events: the system's event list (undervoltage transitions are appended to it).
 *   actuators(u, enabled, v_bus) -> (p_bus, p_drive, p_gear, p_cu, p_fr, p_mech) or None
 *       when an input is not finite (the caller's Python path raises the error);
 *       ElectricalSystem._actuators without compliant gears.
 *   update(t, v_bus, t_amb, f_skin): the thermal, i^2 t, gear-average and undervoltage steps
 *       and the per-joint outputs (the joint loop of ElectricalSystem.step).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <structmember.h>
#include "slots.h"

typedef struct {
    PyObject *thermal, *drive, *avg; /* owned */
    double r_ref, alpha, t_ref, k, tc_m, cv_m, wreg_m;
    double amps, i_cont2, i_peak, i_cont;
    double st_m, v0, ksw, rd, standby;
    double ratio, w_lo, w_hi, eta_lo, eta_hi;
    Py_ssize_t nw;
    double *w, *eta, *dw, *deta; /* one block, owned */
    double tc_g, b_g, wreg_g;
    double f11, f12, f21, f22, a_i2t, r12, r2a, uv_off, uv_on, t_r, t_rp, t_mp;
} Joint;

typedef struct {
    PyObject_HEAD Py_ssize_t n;
    Joint *j;
    PyObject *lists[8]; /* i, tau, wm, pm, pmech, pcu, pfr, lim */
    PyObject *y, *events;
    Py_ssize_t vec[6], jo[6];
    double p_base, h;
} Joints;

/* the parts' attributes, by member slot where the class has one (slots.h) */
static Attr A_t1 = {"t1_degC", NULL, NULL, 0}, A_t2 = {"t2_degC", NULL, NULL, 0};
static Attr A_i2t = {"i2t_A2", NULL, NULL, 0}, A_enabled = {"enabled", NULL, NULL, 0};
static Attr A_limited = {"limited", NULL, NULL, 0}, A_num = {"_num", NULL, NULL, 0};
static Attr A_den = {"_den", NULL, NULL, 0};
static PyObject *s_on, *s_off, *s_joint, *s_vbus;

static int get_d(PyObject *seq, Py_ssize_t i, double *out)
{
    PyObject *o = PySequence_GetItem(seq, i);
    if (o == NULL) return -1;
    *out = PyFloat_AsDouble(o);
    Py_DECREF(o);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

/* n doubles of tuple t from index 0 into out[] */
static int get_ds(PyObject *t, Py_ssize_t n, double **out)
{
    for (Py_ssize_t i = 0; i < n; i++)
        if (get_d(t, i, out[i]) < 0) return -1;
    return 0;
}

static int attr_d(PyObject *o, Attr *a, double *out)
{
    int ok = 1;
    *out = aget_d(o, a, &ok);
    return ok ? 0 : -1;
}

static int set_d(PyObject *o, Attr *a, double x) { return aset_d(o, a, x); }

static int attr_b(PyObject *o, Attr *a) { return atruth(o, a); }

/* list[i] = x (a new float; the list keeps its length) */
static int put(PyObject *list, Py_ssize_t i, double x)
{
    PyObject *v = PyFloat_FromDouble(x);
    if (v == NULL) return -1;
    return PyList_SetItem(list, i, v); /* steals v */
}

static void joints_free_arrays(Joints *self)
{
    if (self->j == NULL) return;
    for (Py_ssize_t i = 0; i < self->n; i++) {
        Joint *jt = &self->j[i];
        Py_XDECREF(jt->thermal);
        Py_XDECREF(jt->drive);
        Py_XDECREF(jt->avg);
        PyMem_Free(jt->w);
    }
    PyMem_Free(self->j);
    self->j = NULL;
}

static void joints_dealloc(Joints *self)
{
    joints_free_arrays(self);
    for (int k = 0; k < 8; k++) Py_XDECREF(self->lists[k]);
    Py_XDECREF(self->y);
    Py_XDECREF(self->events);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int load_table(Joint *jt, PyObject *w, PyObject *eta, PyObject *dw, PyObject *deta)
{
    Py_ssize_t n = PySequence_Size(w);
    if (n < 1 || PySequence_Size(eta) != n || PySequence_Size(dw) != n - 1 ||
        PySequence_Size(deta) != n - 1) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "mesh efficiency table sizes");
        return -1;
    }
    jt->nw = n;
    jt->w = PyMem_Malloc(sizeof(double) * (4 * n));
    if (jt->w == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    jt->eta = jt->w + n;
    jt->dw = jt->eta + n;
    jt->deta = jt->dw + n;
    for (Py_ssize_t i = 0; i < n; i++) {
        if (get_d(w, i, &jt->w[i]) < 0 || get_d(eta, i, &jt->eta[i]) < 0) return -1;
        if (i < n - 1 && (get_d(dw, i, &jt->dw[i]) < 0 || get_d(deta, i, &jt->deta[i]) < 0))
            return -1;
    }
    return 0;
}

static int load_joint(Joint *jt, PyObject *act, PyObject *upd)
{
    PyObject *objs, *mot, *cl, *st, *gt, *gf;
    if (!PyArg_ParseTuple(act, "OOOOOO", &objs, &mot, &cl, &st, &gt, &gf)) return -1;
    PyObject *m, *drive, *comp, *thermal;
    if (!PyArg_ParseTuple(objs, "OOOO", &m, &drive, &comp, &thermal)) return -1;
    if (comp != Py_None) {
        PyErr_SetString(PyExc_ValueError, "compliant gears: use the Python path");
        return -1;
    }
    double *pm[] = {&jt->r_ref, &jt->alpha, &jt->t_ref, &jt->k, &jt->tc_m, &jt->cv_m, &jt->wreg_m};
    double *pc[] = {&jt->amps, &jt->i_cont2, &jt->i_peak, &jt->i_cont};
    double *ps[] = {&jt->st_m, &jt->v0, &jt->ksw, &jt->rd, &jt->standby};
    double *pf[] = {&jt->tc_g, &jt->b_g, &jt->wreg_g};
    if (get_ds(mot, 7, pm) < 0 || get_ds(cl, 4, pc) < 0 || get_ds(st, 5, ps) < 0 ||
        get_ds(gf, 3, pf) < 0)
        return -1;
    PyObject *ratio, *w, *eta, *dw, *deta, *w_lo, *w_hi, *eta_lo, *eta_hi;
    if (!PyArg_ParseTuple(gt, "OOOOOOOOO", &ratio, &w, &eta, &dw, &deta, &w_lo, &w_hi, &eta_lo,
                          &eta_hi))
        return -1;
    jt->ratio = PyFloat_AsDouble(ratio);
    jt->w_lo = PyFloat_AsDouble(w_lo);
    jt->w_hi = PyFloat_AsDouble(w_hi);
    jt->eta_lo = PyFloat_AsDouble(eta_lo);
    jt->eta_hi = PyFloat_AsDouble(eta_hi);
    if (PyErr_Occurred() || load_table(jt, w, eta, dw, deta) < 0) return -1;
    /* upd: (thermal, drive, avg, comp, phi, a_i2t, r12, r2a, uv_off, uv_on, t_r, t_rp, t_mp) */
    PyObject *th2, *d2, *avg, *c2, *phi;
    double a_i2t, r12, r2a, uv_off, uv_on, t_r, t_rp, t_mp;
    if (!PyArg_ParseTuple(upd, "OOOOOdddddddd", &th2, &d2, &avg, &c2, &phi, &a_i2t, &r12, &r2a,
                          &uv_off, &uv_on, &t_r, &t_rp, &t_mp))
        return -1;
    if (th2 != thermal || d2 != drive) {
        PyErr_SetString(PyExc_ValueError, "_act and _upd disagree on the joint's parts");
        return -1;
    }
    double *pp[] = {&jt->f11, &jt->f12, &jt->f21, &jt->f22};
    if (get_ds(phi, 4, pp) < 0) return -1;
    jt->a_i2t = a_i2t;
    jt->r12 = r12;
    jt->r2a = r2a;
    jt->uv_off = uv_off;
    jt->uv_on = uv_on;
    jt->t_r = t_r;
    jt->t_rp = t_rp;
    jt->t_mp = t_mp;
    Py_INCREF(thermal);
    Py_INCREF(drive);
    Py_INCREF(avg);
    jt->thermal = thermal;
    jt->drive = drive;
    jt->avg = avg;
    return 0;
}

static int joints_init(Joints *self, PyObject *args, PyObject *kw)
{
    PyObject *act, *upd, *lists, *yidx, *events;
    double p_base, h;
    if (!PyArg_ParseTuple(args, "O!O!O!O!ddO!", &PyTuple_Type, &act, &PyTuple_Type, &upd,
                          &PyTuple_Type, &lists, &PyTuple_Type, &yidx, &p_base, &h, &PyList_Type,
                          &events))
        return -1;
    Py_ssize_t n = PyTuple_GET_SIZE(act);
    if (PyTuple_GET_SIZE(upd) != n || PyTuple_GET_SIZE(lists) != 8) {
        PyErr_SetString(PyExc_ValueError, "Joints: _act / _upd / lists sizes");
        return -1;
    }
    joints_free_arrays(self);
    self->j = PyMem_Calloc(n > 0 ? n : 1, sizeof(Joint));
    if (self->j == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    self->n = n;
    for (Py_ssize_t i = 0; i < n; i++)
        if (load_joint(&self->j[i], PyTuple_GET_ITEM(act, i), PyTuple_GET_ITEM(upd, i)) < 0)
            return -1;
    for (int k = 0; k < 8; k++) {
        PyObject *l = PyTuple_GET_ITEM(lists, k);
        if (!PyList_Check(l) || PyList_GET_SIZE(l) != n) {
            PyErr_SetString(PyExc_ValueError, "Joints: per-joint lists must be lists of n");
            return -1;
        }
        Py_INCREF(l);
        Py_XSETREF(self->lists[k], l);
    }
    PyObject *y, *vec, *jo;
    if (!PyArg_ParseTuple(yidx, "O!OO", &PyList_Type, &y, &vec, &jo)) return -1;
    Py_ssize_t ny = PyList_GET_SIZE(y);
    for (int k = 0; k < 6; k++) {
        PyObject *pair = PySequence_GetItem(vec, k);
        if (pair == NULL) return -1;
        Py_ssize_t a, b;
        int ok = PyArg_ParseTuple(pair, "nn", &a, &b);
        Py_DECREF(pair);
        if (!ok) return -1;
        PyObject *o = PySequence_GetItem(jo, k);
        if (o == NULL) return -1;
        Py_ssize_t c = PyLong_AsSsize_t(o);
        Py_DECREF(o);
        if (c == -1 && PyErr_Occurred()) return -1;
        if (b - a != n || a < 0 || b > ny || c < 0 || c + n > ny) {
            PyErr_SetString(PyExc_ValueError, "Joints: output offsets outside y");
            return -1;
        }
        self->vec[k] = a;
        self->jo[k] = c;
    }
    Py_INCREF(y);
    Py_XSETREF(self->y, y);
    Py_INCREF(events);
    Py_XSETREF(self->events, events);
    self->p_base = p_base;
    self->h = h;
    return 0;
}

/* bisect.bisect_right(w, x) - 1 for w[0] < x < w[n-1] */
static Py_ssize_t segment(const double *w, Py_ssize_t n, double x)
{
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (x < w[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo - 1;
}

/* the doubles of n positional arguments: 0, or -1 (an error set) */
static int args_d(PyObject *const *args, Py_ssize_t n, double *out)
{
    for (Py_ssize_t k = 0; k < n; k++)
        if ((out[k] = PyFloat_AsDouble(args[k])) == -1.0 && PyErr_Occurred()) return -1;
    return 0;
}

static PyObject *joints_actuators(Joints *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 3 || !PyList_Check(args[0])) {
        PyErr_SetString(PyExc_TypeError, "actuators(u: list, enabled, v_bus)");
        return NULL;
    }
    PyObject *u = args[0];
    const int enabled = PyObject_IsTrue(args[1]);
    double v_bus;
    if (enabled < 0 || args_d(args + 2, 1, &v_bus) < 0) return NULL;
    const Py_ssize_t n = self->n;
    if (PyList_GET_SIZE(u) < 3 * n) {
        PyErr_SetString(PyExc_ValueError, "actuators: u too short");
        return NULL;
    }
    PyObject **L = self->lists;
    double p_bus = self->p_base;
    double p_drive = 0.0, p_gear = 0.0, p_cu_sum = 0.0, p_fr_sum = 0.0, p_mech_sum = 0.0;
    for (Py_ssize_t j = 0; j < n; j++) {
        Joint *jt = &self->j[j];
        double tau_cmd = PyFloat_AsDouble(PyList_GET_ITEM(u, j));
        double qd = PyFloat_AsDouble(PyList_GET_ITEM(u, n + j));
        double q = PyFloat_AsDouble(PyList_GET_ITEM(u, 2 * n + j));
        if (PyErr_Occurred()) return NULL;
        if (!(-1e12 < tau_cmd && tau_cmd < 1e12 && -1e12 < qd && qd < 1e12 && -1e12 < q &&
              q < 1e12))
            Py_RETURN_NONE;
        const double w_gear = qd;
        const double w = jt->ratio * w_gear;
        double t1;
        if (attr_d(jt->thermal, &A_t1, &t1) < 0) return NULL;
        const double r = jt->r_ref * (1.0 + jt->alpha * (t1 - jt->t_ref));
        double i, lim;
        int d_en = enabled ? attr_b(jt->drive, &A_enabled) : 0;
        if (d_en < 0) return NULL;
        if (d_en) {
            double i2t;
            if (attr_d(jt->drive, &A_i2t, &i2t) < 0) return NULL;
            i = tau_cmd * jt->amps;
            const double i_lim = i2t < jt->i_cont2 ? jt->i_peak : jt->i_cont;
            const double v_max = jt->st_m * v_bus;
            const double e = jt->k * w;
            double lo = (-v_max - e) / r;
            double hi = (v_max - e) / r;
            if (-i_lim > lo) lo = -i_lim;
            if (i_lim < hi) hi = i_lim;
            if (lo > hi) lo = hi = hi < 0.0 ? hi : lo;
            int limited;
            if (i > hi) {
                i = hi;
                limited = 1;
            } else if (i < lo) {
                i = lo;
                limited = 1;
            } else
                limited = 0;
            if (aset(jt->drive, &A_limited, limited ? Py_True : Py_False) < 0)
                return NULL;
            lim = limited ? 1.0 : 0.0;
        } else {
            i = 0.0;
            lim = tau_cmd != 0.0 ? 1.0 : 0.0;
        }
        const double t_loss = jt->tc_m * tanh(w / jt->wreg_m) + jt->cv_m * w;
        const double tau_in = jt->k * i - t_loss;
        const double nt = jt->ratio * tau_in;
        const double x = fabs(w);
        double eta;
        if (x <= jt->w_lo)
            eta = jt->eta_lo;
        else if (x >= jt->w_hi)
            eta = jt->eta_hi;
        else {
            const Py_ssize_t kk = segment(jt->w, jt->nw, x);
            eta = jt->eta[kk] + jt->deta[kk] * (x - jt->w[kk]) / jt->dw[kk];
        }
        double kf;
        if (nt * w_gear >= 0.0)
            kf = 1.0 - eta;
        else {
            double eta_b = 2.0 - 1.0 / eta;
            if (0.05 > eta_b) eta_b = 0.05;
            kf = 1.0 / eta_b - 1.0;
        }
        const double s = tanh(w_gear / jt->wreg_g);
        const double tau_out = nt - kf * fabs(nt) * s - jt->tc_g * s - jt->b_g * w_gear;
        p_gear += (nt - tau_out) * w_gear;
        const double p_cu = r * i * i;
        const double p_m = p_cu + jt->k * w * i;
        const double a = fabs(i);
        const double p_in = p_m + ((jt->v0 + jt->ksw * v_bus) * a + jt->rd * a * a) + jt->standby;
        const double p_mech = tau_out * qd;
        const double p_fr = t_loss * w;
        if (put(L[0], j, i) < 0 || put(L[1], j, tau_out) < 0 || put(L[2], j, w) < 0 ||
            put(L[3], j, p_m) < 0 || put(L[4], j, p_mech) < 0 || put(L[5], j, p_cu) < 0 ||
            put(L[6], j, p_fr) < 0 || put(L[7], j, lim) < 0)
            return NULL;
        p_drive += p_in - p_m;
        p_cu_sum += p_cu;
        p_fr_sum += p_fr;
        p_mech_sum += p_mech;
        p_bus += p_in;
    }
    return Py_BuildValue("(dddddd)", p_bus, p_drive, p_gear, p_cu_sum, p_fr_sum, p_mech_sum);
}

static double item(PyObject *list, Py_ssize_t i) { return PyFloat_AsDouble(PyList_GET_ITEM(list, i)); }

static PyObject *joints_update(Joints *self, PyObject *const *args, Py_ssize_t nargs)
{
    double a[4];
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "update(t, v_bus, t_amb, f_skin)");
        return NULL;
    }
    if (args_d(args, 4, a) < 0) return NULL;
    const double t = a[0], v_bus = a[1], t_amb = a[2], f_skin = a[3];
    const Py_ssize_t n = self->n;
    const double h = self->h;
    PyObject **L = self->lists, *y = self->y;
    const Py_ssize_t *vec = self->vec, *jo = self->jo;
    for (Py_ssize_t j = 0; j < n; j++) {
        Joint *jt = &self->j[j];
        const double tau_j = item(L[1], j), p1 = item(L[5], j), pfr = item(L[6], j);
        const double cur = item(L[0], j), wm = item(L[2], j);
        double th1, th2, i2t, num, den;
        if (PyErr_Occurred() || attr_d(jt->thermal, &A_t1, &th1) < 0 ||
            attr_d(jt->thermal, &A_t2, &th2) < 0 || attr_d(jt->drive, &A_i2t, &i2t) < 0 ||
            attr_d(jt->avg, &A_num, &num) < 0 || attr_d(jt->avg, &A_den, &den) < 0)
            return NULL;
        /* TwoNodeThermal.step: exact ZOH with the losses held over the step */
        const double s2 = t_amb + (p1 + pfr) * jt->r2a;
        const double s1 = s2 + p1 * jt->r12;
        const double d1 = th1 - s1, d2 = th2 - s2;
        const double t1 = s1 + jt->f11 * d1 + jt->f12 * d2;
        const double t2 = s2 + jt->f21 * d1 + jt->f22 * d2;
        /* MotorDrive.step: i^2 t monitor */
        const double i2 = cur * cur;
        i2t = i2 + (i2t - i2) * jt->a_i2t;
        /* AverageTorque.add */
        const double w_h = fabs(wm) * h;
        const double t_abs = fabs(tau_j);
        num += w_h * t_abs * t_abs * t_abs;
        den += w_h;
        /* MotorDrive.update_undervoltage */
        const int was = attr_b(jt->drive, &A_enabled);
        if (was < 0) return NULL;
        const int en = was ? v_bus >= jt->uv_off : v_bus > jt->uv_on;
        if (set_d(jt->thermal, &A_t1, t1) < 0 || set_d(jt->thermal, &A_t2, t2) < 0 ||
            set_d(jt->drive, &A_i2t, i2t) < 0 || set_d(jt->avg, &A_num, num) < 0 ||
            set_d(jt->avg, &A_den, den) < 0 ||
            aset(jt->drive, &A_enabled, en ? Py_True : Py_False) < 0)
            return NULL;
        if (en != was) {
            PyObject *ev = Py_BuildValue("(dO{OnOd})", t + h, en ? s_on : s_off, s_joint,
                                         (Py_ssize_t)j, s_vbus, v_bus);
            if (ev == NULL) return NULL;
            int r = PyList_Append(self->events, ev);
            Py_DECREF(ev);
            if (r < 0) return NULL;
        }
        const double zone = t_abs <= jt->t_r ? 0.0 : t_abs <= jt->t_rp ? 1.0 : t_abs <= jt->t_mp ? 2.0 : 3.0;
        const double avg = den > 0.0 ? pow(num / den, 1.0 / 3.0) : 0.0;
        if (put(y, jo[0] + j, t1) < 0 || put(y, jo[1] + j, t2) < 0 ||
            put(y, jo[2] + j, t_amb + f_skin * (t2 - t_amb)) < 0 ||
            put(y, jo[3] + j, en ? 1.0 : 0.0) < 0 || put(y, jo[4] + j, zone) < 0 ||
            put(y, jo[5] + j, avg) < 0)
            return NULL;
        /* the six per-joint vectors (tau, i, wm, p_motor, p_mech, limited): y[a:b] = list */
        static const int src[6] = {1, 0, 2, 3, 4, 7};
        for (int k = 0; k < 6; k++) {
            PyObject *v = PyList_GET_ITEM(L[src[k]], j);
            Py_INCREF(v);
            PyList_SetItem(y, vec[k] + j, v);
        }
    }
    Py_RETURN_NONE;
}

static PyMethodDef joints_methods[] = {
    {"actuators", (PyCFunction)(void (*)(void))joints_actuators, METH_FASTCALL,
     "actuators(u, enabled, v_bus) -> (p_bus, p_drive, p_gear, p_cu, p_fr, p_mech) or None"},
    {"update", (PyCFunction)(void (*)(void))joints_update, METH_FASTCALL,
     "update(t, v_bus, t_amb, f_skin): slow states and per-joint outputs of the step"},
    {NULL}};

static PyTypeObject JointsType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_joints.Joints",
    .tp_basicsize = sizeof(Joints),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "the per-joint loops of ElectricalSystem.step (rigid gears)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)joints_init,
    .tp_dealloc = (destructor)joints_dealloc,
    .tp_methods = joints_methods,
};

static struct PyModuleDef moddef = {PyModuleDef_HEAD_INIT, "_joints",
                                    "per-joint loops of the electrical step", -1, NULL};

PyMODINIT_FUNC PyInit__joints(void)
{
    if (PyType_Ready(&JointsType) < 0) return NULL;
    PyObject *m = PyModule_Create(&moddef);
    if (m == NULL) return NULL;
#define INTERN(var, s) \
    if ((var = PyUnicode_InternFromString(s)) == NULL) return NULL
    Attr *attrs[] = {&A_t1, &A_t2, &A_i2t, &A_enabled, &A_limited, &A_num, &A_den};
    for (size_t k = 0; k < sizeof attrs / sizeof attrs[0]; k++)
        if (intern_attr(attrs[k]) < 0) return NULL;
    INTERN(s_on, "drive_enabled");
    INTERN(s_off, "drive_undervoltage");
    INTERN(s_joint, "joint");
    INTERN(s_vbus, "v_bus");
    Py_INCREF(&JointsType);
    if (PyModule_AddObject(m, "Joints", (PyObject *)&JointsType) < 0) return NULL;
    return m;
}
