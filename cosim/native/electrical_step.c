/*
 * _electrical_step: electrical/system.py ElectricalSystem.step in C, the same statements on
 * the same objects (their slots, see slots.h), for the C joint loops and a step whose power
 * the pack supplies and that starts no brake-chopper event.  Compiled without fused
 * multiply-add: the doubles are the Python ones (tests/electrical/test_system_hot_path.py
 * runs every case both ways).
 *
 *   step(sys, t, h) -> bool   (after the step's step-length test)
 *       True: done (actuators, sink powers, chopper power, then ``tail`` below: the pack
 *       current, the bookkeeping of the sinks, the battery step, the joints' slow states,
 *       the outputs, written into the list ``y`` item by item).  False: the Python
 *       statements must run (the pack cannot supply the power -- brown-out or error --, the
 *       chopper switches on, a non-finite input, or an object is not what the hot path
 *       expects); what was written by then the Python statements write again the same way.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <structmember.h>
#include "slots.h"

ATTR(battery); ATTR(_chopping); ATTR(_p); ATTR(_e); ATTR(_e_c); ATTR(_e_batt); ATTR(params);
ATTR(ambient_degC); ATTR(skin_temperature_fraction); ATTR(_native); ATTR(y); ATTR(_k_scalars);
ATTR(_v_bus); ATTR(_i_b); ATTR(_win); ATTR(_ocv); ATTR(_v1); ATTR(_v2); ATTR(_r0); ATTR(_eta);
ATTR(p); ATTR(cells_in_series); ATTR(step); ATTR(outputs); ATTR(update); ATTR(add);
ATTR(u); ATTR(_cutoff); ATTR(actuators); ATTR(baseline_power_W); ATTR(max_V); ATTR(max_charge_current_A);
static Attr *ATTRS[] = {&A_battery, &A__chopping, &A__p, &A__e, &A__e_c, &A__e_batt,
                        &A_params, &A_ambient_degC, &A_skin_temperature_fraction, &A__native,
                        &A_y, &A__k_scalars, &A__v_bus, &A__i_b, &A__win, &A__ocv, &A__v1,
                        &A__v2, &A__r0, &A__eta, &A_p, &A_cells_in_series, &A_step,
                        &A_outputs, &A_update, &A_add, &A_u, &A__cutoff, &A_actuators,
                        &A_baseline_power_W, &A_max_V, &A_max_charge_current_A};

/* the sink names of electrical/system.py SINKS used here, interned */
enum { K_BASE, K_DRIVE, K_CHOP, K_CU, K_FR, K_GEAR, K_COMP, K_MECH, K_BATT, N_K };
static const char *KNAMES[N_K] = {"baseline",   "loss_drive", "loss_chopper",
                                  "loss_copper", "loss_motor_friction", "loss_gear",
                                  "compliance", "mech_joint", "loss_batt"};
static PyObject *KEYS[N_K];

static int dget(PyObject *d, int k, double *v) /* d[KEYS[k]] as a double: 0, or -1 */
{
    PyObject *x = PyDict_GetItemWithError(d, KEYS[k]); /* borrowed */
    if (x == NULL) {
        if (!PyErr_Occurred()) PyErr_SetObject(PyExc_KeyError, KEYS[k]);
        return -1;
    }
    *v = PyFloat_AsDouble(x);
    return *v == -1.0 && PyErr_Occurred() ? -1 : 0;
}

static int dset(PyObject *d, int k, double v)
{
    PyObject *x = PyFloat_FromDouble(v);
    int r;
    if (x == NULL) return -1;
    r = PyDict_SetItem(d, KEYS[k], x);
    Py_DECREF(x);
    return r;
}

/* obj.<a>(args[1..n]) as a method call (no bound method object); args[0] is set to obj */
static PyObject *call_method(PyObject *obj, Attr *a, PyObject **args, size_t n)
{
    args[0] = obj;
    return PyObject_VectorcallMethod(a->name, args, n + 1, NULL);
}

/* obj.<a>(args...) */
static PyObject *call(PyObject *obj, Attr *a, PyObject *const *args, size_t n)
{
    PyObject *f = aget(obj, a), *r;
    if (f == NULL) return NULL;
    r = PyObject_Vectorcall(f, args, n, NULL);
    Py_DECREF(f);
    return r;
}

/* Battery.step / Battery.outputs run their C twins (cosim/native/battery.c) when it is
 * built: called here directly on an object of exactly that class (set_battery), without
 * the method's Python frame -- each costs ~1 us in a step, after the solver's */
static PyObject *bat_type, *bat_fns[2]; /* NULL: the methods */

static PyObject *bat_call(PyObject *bat, int k, Attr *a, PyObject **args, size_t n)
{
    if (bat_type == NULL || (PyObject *)Py_TYPE(bat) != bat_type) return call(bat, a, args + 1, n);
    args[0] = bat;
    return PyObject_Vectorcall(bat_fns[k], args, n + 1, NULL);
}

/* set_battery(cls, step, outputs) | set_battery(None, None, None) */
static PyObject *set_battery(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 3 || (args[0] != Py_None && (!PyType_Check(args[0]) || !PyCallable_Check(args[1]) ||
                                              !PyCallable_Check(args[2])))) {
        PyErr_SetString(PyExc_TypeError, "set_battery(cls, step, outputs) or (None, None, None)");
        return NULL;
    }
    Py_CLEAR(bat_type);
    Py_CLEAR(bat_fns[0]);
    Py_CLEAR(bat_fns[1]);
    if (args[0] != Py_None) {
        bat_type = Py_NewRef(args[0]);
        bat_fns[0] = Py_NewRef(args[1]);
        bat_fns[1] = Py_NewRef(args[2]);
    }
    Py_RETURN_NONE;
}

/* y[ks] = the n values (new references, stolen: each is released here), for a list y and
 * a slice ks of length n straight into its items, else through the slice assignment */
static int set_scalars(PyObject *y, PyObject *ks, PyObject **v, Py_ssize_t n)
{
    Py_ssize_t start, stop, step;
    int r = -1;
    for (Py_ssize_t k = 0; k < n; k++)
        if (v[k] == NULL) goto done;
    if (PyList_CheckExact(y) && PySlice_Check(ks) && PySlice_Unpack(ks, &start, &stop, &step) == 0 &&
        step == 1 && PySlice_AdjustIndices(PyList_GET_SIZE(y), &start, &stop, step) == n) {
        for (Py_ssize_t k = 0; k < n; k++) {
            PyObject *old = PyList_GET_ITEM(y, start + k);
            PyList_SET_ITEM(y, start + k, v[k]);
            v[k] = NULL;
            Py_DECREF(old);
        }
        r = 0;
        goto done;
    }
    if (PyErr_Occurred()) goto done;
    PyObject *t = PyTuple_New(n);
    if (t == NULL) goto done;
    for (Py_ssize_t k = 0; k < n; k++) {
        PyTuple_SET_ITEM(t, k, v[k]);
        v[k] = NULL;
    }
    r = PyObject_SetItem(y, ks, t);
    Py_DECREF(t);
done:
    for (Py_ssize_t k = 0; k < n; k++) Py_XDECREF(v[k]);
    return r;
}

/* the rest of ElectricalSystem.step after the actuators and the chopper's power (`step`
 * below passes what it has read: the pack, the sink powers dict and its values pv, the
 * parameters, the joints' C object): the pack current, the bookkeeping of the sinks, the
 * battery step, the joints' slow states, the outputs.  Py_True: done; Py_False: the Python
 * statements must run (nothing written here yet); NULL: an error.  Borrowed result. */
static PyObject *tail(PyObject *sys, PyObject *bat, PyObject *ps, double *pv, PyObject *params,
                      PyObject *native, double p_bus, double p_chop, PyObject *t_obj,
                      PyObject *h_obj)
{
    PyObject *es = NULL, *r = NULL, *win = NULL, *y = NULL, *ks = NULL, *out = NULL;
    PyObject *bp = NULL, *tmp = NULL;
    int ok = 1;
    const double h = PyFloat_AsDouble(h_obj);
    if (h == -1.0 && PyErr_Occurred()) return NULL;
    if ((es = aget(sys, &A__e)) == NULL || (win = aget(sys, &A__win)) == NULL) goto done;
    const int chopping = atruth(sys, &A__chopping);
    if (chopping < 0) goto done;
    if (!PyDict_CheckExact(es) || (p_chop > 0.0 && !chopping)) { /* a chopper event */
        r = Py_False;
        goto done;
    }
    /* Battery.bus_current: solve_bus_current(P, OCV - v1 - v2, R0) */
    const double ocv = aget_d(bat, &A__ocv, &ok), v1 = aget_d(bat, &A__v1, &ok);
    const double v2 = aget_d(bat, &A__v2, &ok), r0 = aget_d(bat, &A__r0, &ok);
    const double eta = aget_d(bat, &A__eta, &ok);
    if (!ok) goto done;
    const double pw = p_bus + p_chop, e_v = ocv - v1 - v2;
    double i_b;
    if (r0 <= 0.0) i_b = pw / e_v;
    else {
        const double disc = e_v * e_v - 4.0 * r0 * pw;
        if (disc < 0.0) { /* saturated: brown-out or the error, in Python */
            r = Py_False;
            goto done;
        }
        i_b = 2.0 * pw / (e_v + sqrt(disc));
    }
    double ev[N_K];
    for (int k = 0; k < N_K; k++)
        if (dget(es, k, &ev[k]) < 0) goto done;
    const double e_c = aget_d(sys, &A__e_c, &ok), e_batt = aget_d(sys, &A__e_batt, &ok);
    if (!ok) goto done;
    const double t_amb = aget_d(params, &A_ambient_degC, &ok);
    const double f_skin = aget_d(params, &A_skin_temperature_fraction, &ok);
    if (!ok) goto done;
    if ((bp = aget(bat, &A_p)) == NULL) goto done;
    const double ns = aget_d(bp, &A_cells_in_series, &ok);
    if (!ok) goto done;
    /* from here on the statements of ElectricalSystem.step change the state */
    if (aset(sys, &A__chopping, p_chop > 0.0 ? Py_True : Py_False) < 0) goto done;
    const double v_bus = ocv - v1 - v2 - r0 * i_b;                  /* terminal_voltage */
    const double p_chem = i_b >= 0.0 ? ocv * i_b : ocv * eta * i_b; /* chemical_power_W */
    const double p_loss_batt = p_chem - v_bus * i_b;
    if (dset(ps, K_CHOP, p_chop) < 0 || dset(ps, K_BATT, p_loss_batt) < 0) goto done;
    pv[K_CHOP] = p_chop;
    pv[K_BATT] = p_loss_batt;
    static const int order[] = {K_BATT, K_BASE, K_DRIVE, K_CHOP, K_CU,
                                K_FR,   K_GEAR, K_COMP,  K_MECH};
    for (int j = 0; j < N_K; j++) {
        const int k = order[j];
        ev[k] += pv[k] * h;
        if (dset(es, k, ev[k]) < 0) goto done;
    }
    const double de = p_chem * h - e_c; /* Kahan-compensated sum */
    const double e = e_batt + de;
    if (aset_d(sys, &A__e_c, (e - e_batt) - de) < 0 || aset_d(sys, &A__e_batt, e) < 0) goto done;
    PyObject *a3[4] = {NULL, NULL, NULL, NULL}; /* a3[0]: for bat_call */
    if ((a3[1] = PyFloat_FromDouble(i_b)) == NULL) goto done;
    a3[2] = h_obj;
    if ((a3[3] = PyFloat_FromDouble(t_amb)) == NULL) {
        Py_DECREF(a3[1]);
        goto done;
    }
    tmp = bat_call(bat, 0, &A_step, a3, 3); /* bat.step(i_b, h, t_amb) */
    Py_DECREF(a3[1]);
    Py_DECREF(a3[3]);
    if (tmp == NULL) goto done;
    Py_CLEAR(tmp);
    PyObject *a4[5] = {NULL, t_obj, NULL, NULL, NULL}; /* native.update(t, v_bus, ...) */
    a4[2] = PyFloat_FromDouble(v_bus);
    a4[3] = PyFloat_FromDouble(t_amb);
    a4[4] = PyFloat_FromDouble(f_skin);
    if (a4[2] && a4[3] && a4[4]) tmp = call_method(native, &A_update, a4, 4);
    for (int k = 2; k < 5; k++) Py_XDECREF(a4[k]);
    if (tmp == NULL) goto done;
    Py_CLEAR(tmp);
    if (aset_d(sys, &A__v_bus, v_bus) < 0 || aset_d(sys, &A__i_b, i_b) < 0) goto done;
    PyObject *a0[1] = {NULL};
    if ((out = bat_call(bat, 1, &A_outputs, a0, 0)) == NULL) goto done; /* bat.outputs() */
    if (!PyTuple_Check(out) || PyTuple_GET_SIZE(out) != 6) {
        PyErr_SetString(PyExc_TypeError, "tail: battery outputs");
        goto done;
    }
    if ((y = aget(sys, &A_y)) == NULL || (ks = aget(sys, &A__k_scalars)) == NULL) goto done;
    /* y[self._k_scalars] = (...): soc, soe, ocv, cutoff, t_batt, e_rc from the pack's outputs */
#define O(k) Py_NewRef(PyTuple_GET_ITEM(out, k))
#define F(x) PyFloat_FromDouble(x)
    PyObject *v[] = {F(v_bus),       F(v_bus / ns),  F(i_b),         O(0),          O(1),
                     O(2),           F(v_bus * i_b), F(e),           O(3),          O(4),
                     F(pv[K_CU]),    F(pv[K_FR]),    F(pv[K_DRIVE]), F(pv[K_GEAR]), F(p_chop),
                     F(pv[K_COMP]),  F(p_loss_batt), F(pv[K_BASE]),  F(ev[K_BATT]), F(ev[K_BASE]),
                     F(ev[K_DRIVE]), F(ev[K_CHOP]),  F(ev[K_CU]),    F(ev[K_FR]),   F(ev[K_GEAR]),
                     F(ev[K_COMP]),  F(ev[K_MECH]),  O(5)};
#undef O
#undef F
    if (set_scalars(y, ks, v, sizeof v / sizeof v[0]) < 0) goto done;
    if (win != Py_None) {
        PyObject *a2[3] = {sys, NULL, h_obj};
        if ((a2[1] = PyFloat_FromDouble(i_b)) == NULL) goto done;
        tmp = call(win, &A_add, a2, 3);
        Py_DECREF(a2[1]);
        if (tmp == NULL) goto done;
        Py_CLEAR(tmp);
    }
    r = Py_True;
done:
    Py_XDECREF(es);
    Py_XDECREF(win);
    Py_XDECREF(y);
    Py_XDECREF(ks);
    Py_XDECREF(out);
    Py_XDECREF(bp);
    Py_XDECREF(tmp);
    return r;
}

/* step(sys, t, h) -> bool: ElectricalSystem.step after its step-length test, for the C
 * joint loops: _actuators (the joints' C call and _sink_powers), the brake chopper's power
 * (_chopper, Battery.max_charge_power_W) and the tail above.  False, with nothing changed
 * that the Python statements would not write again the same way: they must run (the joints
 * decline a non-finite input, or the tail declines). */
static PyObject *step(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "step(sys, t, h)");
        return NULL;
    }
    PyObject *sys = args[0], *bat = NULL, *native = NULL, *u = NULL, *vb = NULL, *r = NULL;
    PyObject *ps = NULL, *params = NULL, *bp = NULL, *res = NULL;
    int ok = 1;
    if ((bat = aget(sys, &A_battery)) == NULL || (native = aget(sys, &A__native)) == NULL)
        goto done;
    if (native == Py_None) {
        res = Py_False;
        goto done;
    }
    const int cut = atruth(bat, &A__cutoff);
    if (cut < 0 || (u = aget(sys, &A_u)) == NULL || (vb = aget(sys, &A__v_bus)) == NULL) goto done;
    PyObject *aa[4] = {NULL, u, cut ? Py_False : Py_True, vb}; /* enabled = not bat.cutoff */
    if ((r = call_method(native, &A_actuators, aa, 3)) == NULL) goto done;
    if (r == Py_None) { /* a non-finite input: the Python loop reports it */
        res = Py_False;
        goto done;
    }
    double q[6];
    if (!PyTuple_Check(r) || PyTuple_GET_SIZE(r) != 6) {
        PyErr_SetString(PyExc_TypeError, "step: the joints' actuators result");
        goto done;
    }
    for (int k = 0; k < 6; k++)
        if ((q[k] = PyFloat_AsDouble(PyTuple_GET_ITEM(r, k))) == -1.0 && PyErr_Occurred())
            goto done;
    /* _sink_powers(p_drive, p_gear, 0.0, p_cu, p_fr, p_mech) */
    if ((ps = aget(sys, &A__p)) == NULL || (params = aget(sys, &A_params)) == NULL) goto done;
    const double base = aget_d(params, &A_baseline_power_W, &ok);
    if (!ok || !PyDict_CheckExact(ps)) {
        if (ok) res = Py_False;
        goto done;
    }
    /* the sink powers, written in this order; tail gets them here, not read back */
    double pv[N_K] = {0.0};
    pv[K_BASE] = base, pv[K_DRIVE] = q[1], pv[K_GEAR] = q[2], pv[K_COMP] = 0.0;
    pv[K_CU] = q[3], pv[K_FR] = q[4], pv[K_MECH] = q[5];
    static const int written[] = {K_BASE, K_DRIVE, K_GEAR, K_COMP, K_CU, K_FR, K_MECH};
    for (size_t j = 0; j < sizeof written / sizeof written[0]; j++)
        if (dset(ps, written[j], pv[written[j]]) < 0) goto done;
    const double p_bus = q[0];
    double p_chop = 0.0;
    if (p_bus < 0.0) { /* _chopper: regeneration beyond the pack's charge limit */
        const double ocv = aget_d(bat, &A__ocv, &ok), v1 = aget_d(bat, &A__v1, &ok);
        const double v2 = aget_d(bat, &A__v2, &ok), r0 = aget_d(bat, &A__r0, &ok);
        if (!ok || (bp = aget(bat, &A_p)) == NULL) goto done;
        const double e = ocv - v1 - v2, vmax = aget_d(bp, &A_max_V, &ok);
        double j = aget_d(bp, &A_max_charge_current_A, &ok), pmax;
        if (!ok) goto done;
        if (r0 > 0.0) {
            const double jv = (vmax - e) / r0;
            if (jv < j) j = jv; /* min(j, ...): the first when equal, as min() */
        } else if (e >= vmax)
            j = 0.0;
        pmax = j <= 0.0 ? 0.0 : (e + r0 * j) * j;
        const double x = -p_bus - pmax;
        p_chop = x > 0.0 ? x : 0.0; /* max(0.0, x): 0.0 unless x is larger, as max() */
    }
    res = tail(sys, bat, ps, pv, params, native, p_bus, p_chop, args[1], args[2]); /* borrowed */
done:
    Py_XINCREF(res);
    Py_XDECREF(bat);
    Py_XDECREF(native);
    Py_XDECREF(u);
    Py_XDECREF(vb);
    Py_XDECREF(r);
    Py_XDECREF(ps);
    Py_XDECREF(params);
    Py_XDECREF(bp);
    return res;
}

static PyMethodDef methods[] = {
    {"step", (PyCFunction)(void (*)(void))step, METH_FASTCALL,
     "ElectricalSystem.step after its step-length test (see the source)"},
    {"set_battery", (PyCFunction)(void (*)(void))set_battery, METH_FASTCALL,
     "the battery class whose step / outputs C twins step calls directly"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_electrical_step", NULL, -1,
                                    methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__electrical_step(void)
{
    for (size_t k = 0; k < sizeof ATTRS / sizeof ATTRS[0]; k++)
        if (intern_attr(ATTRS[k]) < 0) return NULL;
    for (int k = 0; k < N_K; k++)
        if ((KEYS[k] = PyUnicode_InternFromString(KNAMES[k])) == NULL) return NULL;
    return PyModule_Create(&module);
}
