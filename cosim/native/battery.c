/*
 * _battery: electrical/battery.py Battery.step and Battery.outputs in C, the same statements
 * on the same object (its slots, see slots.h): the Python methods stay the reference and the
 * Battery the owner of the state; compiled without fused multiply-add, with libm's exp and
 * expm1 (the functions math.exp / math.expm1 call), so the doubles are the Python ones
 * (tests/electrical/test_battery_native.py; whole runs identical, bench/compare_runs.py).
 *
 *   step(bat, i_A, h, t_amb_degC) -> None       Battery.step
 *   outputs(bat) -> (soc, soe, ocv, cutoff, t_degC, stored_rc_energy_J)   Battery.outputs
 *
 * A table-segment change (rare: SOC leaves the cached segment) calls the Python
 * ``bat._set_segment(soc)`` as Battery.step does.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <structmember.h>
#include "slots.h"

#define KELVIN_OFFSET 273.15 /* electrical/battery.py */

ATTR(_f); ATTR(_h); ATTR(_f_a); ATTR(_a1); ATTR(_a2); ATTR(_b_th); ATTR(_tau1); ATTR(_tau2);
ATTR(_g_th); ATTR(_c_th); ATTR(_ocv); ATTR(_v1); ATTR(_v2); ATTR(_r0); ATTR(_eta); ATTR(thermal);
ATTR(t_degC); ATTR(_r1_ref); ATTR(_r2_ref); ATTR(_c1); ATTR(_c2); ATTR(_dudt); ATTR(_heat);
ATTR(_q_C); ATTR(_soc_c); ATTR(_soc); ATTR(_lo); ATTR(_hi); ATTR(_ref); ATTR(_d0); ATTR(_ds);
ATTR(_v0); ATTR(_vs); ATTR(_tref); ATTR(_s0); ATTR(_ss); ATTR(_ea_r); ATTR(_inv_tref);
ATTR(_r0_ref); ATTR(_inv_ns); ATTR(_v_cell); ATTR(_v_cut); ATTR(_cutoff); ATTR(_g0);
ATTR(_e_0); ATTR(_e_full);
static Attr *ATTRS[] = {
    &A__f,     &A__h,      &A__f_a,    &A__a1,       &A__a2,    &A__b_th,   &A__tau1,
    &A__tau2,  &A__g_th,   &A__c_th,   &A__ocv,      &A__v1,    &A__v2,     &A__r0,
    &A__eta,   &A_thermal, &A_t_degC,  &A__r1_ref,   &A__r2_ref, &A__c1,    &A__c2,
    &A__dudt,  &A__heat,   &A__q_C,    &A__soc_c,    &A__soc,   &A__lo,     &A__hi,
    &A__ref,   &A__d0,     &A__ds,     &A__v0,       &A__vs,    &A__tref,   &A__s0,
    &A__ss,    &A__ea_r,   &A__inv_tref, &A__r0_ref, &A__inv_ns, &A__v_cell, &A__v_cut,
    &A__cutoff, &A__g0,    &A__e_0,    &A__e_full};

#define GET(o, n) aget_d(o, &A_##n, &ok)
#define SET(o, n, v)                                                                       \
    do {                                                                                   \
        if (aset_d(o, &A_##n, v) < 0) goto fail;                                           \
    } while (0)

static PyObject *step(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "step(bat, i_A, h, t_amb_degC)");
        return NULL;
    }
    PyObject *bat = args[0], *thermal = NULL;
    int ok = 1;
    const double i = PyFloat_AsDouble(args[1]), h = PyFloat_AsDouble(args[2]);
    const double t_amb = PyFloat_AsDouble(args[3]);
    if (PyErr_Occurred()) return NULL;
    double f = GET(bat, _f);
    const double h_old = GET(bat, _h), f_a = GET(bat, _f_a);
    if (!ok) return NULL;
    if (h != h_old || fabs(f - f_a) > 1e-6 * f) {
        const double tau1 = GET(bat, _tau1), tau2 = GET(bat, _tau2), g_th = GET(bat, _g_th);
        const double c_th = GET(bat, _c_th);
        if (!ok) return NULL;
        SET(bat, _h, h);
        SET(bat, _f_a, f);
        SET(bat, _a1, exp(-h / (tau1 * f)));
        SET(bat, _a2, exp(-h / (tau2 * f)));
        SET(bat, _b_th, -expm1(-h * g_th / c_th));
    }
    double ocv = GET(bat, _ocv);
    const double v1 = GET(bat, _v1), v2 = GET(bat, _v2), r0_old = GET(bat, _r0);
    const double eta = GET(bat, _eta);
    if (!ok) return NULL;
    double loss = (r0_old * i + v1 + v2) * i, i_s;
    if (i >= 0.0) i_s = i;
    else {
        i_s = eta * i;
        loss -= (1.0 - eta) * ocv * i;
    }
    if ((thermal = aget(bat, &A_thermal)) == NULL) return NULL;
    double t = GET(thermal, t_degC);
    const double r1 = GET(bat, _r1_ref), r2 = GET(bat, _r2_ref), a1 = GET(bat, _a1);
    const double a2 = GET(bat, _a2), c1 = GET(bat, _c1), c2 = GET(bat, _c2);
    const double dudt_old = GET(bat, _dudt), q_c = GET(bat, _q_C), soc_c = GET(bat, _soc_c);
    const double soc_old = GET(bat, _soc), g_th = GET(bat, _g_th), b_th = GET(bat, _b_th);
    if (!ok) goto fail;
    const double u1 = r1 * f * i, u2 = r2 * f * i;
    const double v1n = u1 + (v1 - u1) * a1, v2n = u2 + (v2 - u2) * a2;
    const double de_rc = 0.5 * (c1 * (v1n - v1) * (v1n + v1) + c2 * (v2n - v2) * (v2n + v2));
    const double heat = loss - de_rc / h - i_s * (t + KELVIN_OFFSET) * dudt_old;
    SET(bat, _heat, heat);
    const double dq = -i_s * h / q_c - soc_c;
    const double soc = soc_old + dq;
    SET(bat, _soc_c, (soc - soc_old) - dq);
    SET(bat, _soc, soc);
    SET(bat, _v1, v1n);
    SET(bat, _v2, v2n);
    t += (t_amb + heat / g_th - t) * b_th;
    SET(thermal, t_degC, t);
    const double lo = GET(bat, _lo), hi = GET(bat, _hi);
    if (!ok) goto fail;
    if (!(lo <= soc && soc < hi)) { /* a new table segment: the Python method */
        PyObject *r = PyObject_CallMethod(bat, "_set_segment", "d", soc);
        if (r == NULL) goto fail;
        Py_DECREF(r);
    }
    const double x = soc - GET(bat, _ref);
    const double d0 = GET(bat, _d0), ds = GET(bat, _ds), v0 = GET(bat, _v0), vs = GET(bat, _vs);
    const double tref = GET(bat, _tref), s0 = GET(bat, _s0), ss = GET(bat, _ss);
    const double ea_r = GET(bat, _ea_r), inv_tref = GET(bat, _inv_tref);
    const double r0_ref = GET(bat, _r0_ref), inv_ns = GET(bat, _inv_ns);
    const double v_cut = GET(bat, _v_cut);
    if (!ok) goto fail;
    const double dudt = d0 + ds * x;
    SET(bat, _dudt, dudt);
    ocv = v0 + vs * x + dudt * (t - tref);
    SET(bat, _ocv, ocv);
    f = (s0 + ss * x) * exp(ea_r * (1.0 / (t + KELVIN_OFFSET) - inv_tref));
    SET(bat, _f, f);
    const double r0 = r0_ref * f;
    SET(bat, _r0, r0);
    const double v_cell = (ocv - v1n - v2n - r0 * i) * inv_ns;
    SET(bat, _v_cell, v_cell);
    if ((soc <= 0.0 || v_cell < v_cut) && aset(bat, &A__cutoff, Py_True) < 0) goto fail;
    Py_DECREF(thermal);
    Py_RETURN_NONE;
fail:
    Py_XDECREF(thermal);
    return NULL;
}

static PyObject *outputs(PyObject *mod, PyObject *bat)
{
    (void)mod;
    int ok = 1;
    PyObject *thermal = aget(bat, &A_thermal);
    if (thermal == NULL) return NULL;
    const double t = GET(thermal, t_degC);
    Py_DECREF(thermal);
    const double soc = GET(bat, _soc), ref = GET(bat, _ref), q_c = GET(bat, _q_C);
    const double g0 = GET(bat, _g0), v0 = GET(bat, _v0), vs = GET(bat, _vs), e0 = GET(bat, _e_0);
    const double e_full = GET(bat, _e_full), ocv = GET(bat, _ocv), v1 = GET(bat, _v1);
    const double v2 = GET(bat, _v2), c1 = GET(bat, _c1), c2 = GET(bat, _c2);
    const int cut = atruth(bat, &A__cutoff);
    if (!ok || cut < 0) return NULL;
    const double x = soc - ref;
    const double e_left = q_c * (g0 + x * (v0 + 0.5 * vs * x)) - e0;
    return Py_BuildValue("(dddddd)", soc, e_left / e_full, ocv, cut ? 1.0 : 0.0, t,
                         0.5 * (c1 * v1 * v1 + c2 * v2 * v2));
}

static PyMethodDef methods[] = {
    {"step", (PyCFunction)(void (*)(void))step, METH_FASTCALL, "Battery.step (see the source)"},
    {"outputs", (PyCFunction)outputs, METH_O, "Battery.outputs"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_battery", NULL, -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__battery(void)
{
    for (size_t k = 0; k < sizeof ATTRS / sizeof ATTRS[0]; k++)
        if (intern_attr(ATTRS[k]) < 0) return NULL;
    return PyModule_Create(&module);
}
