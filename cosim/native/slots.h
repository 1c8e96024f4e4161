/*
 * slots.h: attribute access by member slot for the C twins in cosim/native/.
 *
 * The objects of the hot paths (e.g. CanBus, DriveNode in cosim/can_*.py, Battery in
 * electrical/battery.py) declare __slots__, so an attribute is a pointer at a fixed offset
 * of the object.  Each attribute name caches the offset for the type it last saw (checked at
 * every access); an object without that member slot takes the generic lookup, so any object
 * works, only slower.  (Measured: the generic PyObject_GetAttr of an instance-dict attribute
 * costs as much as Python 3.11's specialised bytecode, so C twins pay off only with slots.)
 * Declare one with ATTR(name) and call intern_attr on it at module init.
 */
#ifndef EXOCOSIM_SLOTS_H
#define EXOCOSIM_SLOTS_H
#include <Python.h>
#include <structmember.h>

typedef struct {
    const char *s;
    PyObject *name;
    PyTypeObject *tp;
    Py_ssize_t off; /* 0: no member slot in tp */
} Attr;

static inline void learn_attr(PyTypeObject *tp, Attr *a)
{
    PyObject *d = _PyType_Lookup(tp, a->name); /* borrowed */
    a->off = 0;
    if (d != NULL && Py_IS_TYPE(d, &PyMemberDescr_Type)) {
        PyMemberDef *m = ((PyMemberDescrObject *)d)->d_member;
        if (m->type == T_OBJECT_EX && !(m->flags & READONLY)) a->off = m->offset;
    }
    a->tp = tp;
}

/* new reference to o.<a>, or NULL with an exception set */
static inline PyObject *aget(PyObject *o, Attr *a)
{
    if (Py_TYPE(o) != a->tp) learn_attr(Py_TYPE(o), a);
    if (a->off) {
        PyObject *v = *(PyObject **)((char *)o + a->off);
        if (v != NULL) {
            Py_INCREF(v);
            return v;
        }
    }
    return PyObject_GetAttr(o, a->name);
}

static inline int aset(PyObject *o, Attr *a, PyObject *v)
{
    if (Py_TYPE(o) != a->tp) learn_attr(Py_TYPE(o), a);
    if (a->off) {
        PyObject **p = (PyObject **)((char *)o + a->off), *old = *p;
        Py_INCREF(v);
        *p = v;
        Py_XDECREF(old);
        return 0;
    }
    return PyObject_SetAttr(o, a->name, v);
}

/* PyLong_AsLongLong: the same result and errors; on LP64 through PyLong_AsLong, whose loop
 * over the digits is several times cheaper than the byte-array conversion PyLong_AsLongLong
 * (CPython 3.11) takes for every int of two or more digits -- a time in ns is >= 2^30 */
static inline long long as_ll(PyObject *v)
{
#if SIZEOF_LONG == 8
    return PyLong_AsLong(v);
#else
    return PyLong_AsLongLong(v);
#endif
}

static inline long long aget_ll(PyObject *o, Attr *a, int *ok)
{
    PyObject *v = aget(o, a);
    long long r;
    if (v == NULL) {
        *ok = 0;
        return -1;
    }
    r = as_ll(v);
    Py_DECREF(v);
    if (r == -1 && PyErr_Occurred()) *ok = 0;
    return r;
}

static inline int aset_ll(PyObject *o, Attr *a, long long v)
{
    PyObject *x = PyLong_FromLongLong(v);
    int r;
    if (x == NULL) return -1;
    r = aset(o, a, x);
    Py_DECREF(x);
    return r;
}

static inline int aadd_ll(PyObject *o, Attr *a, long long d) /* o.<a> += d */
{
    int ok = 1;
    const long long v = aget_ll(o, a, &ok);
    return ok ? aset_ll(o, a, v + d) : -1;
}

static inline int atruth(PyObject *o, Attr *a)
{
    PyObject *v = aget(o, a);
    int r;
    if (v == NULL) return -1;
    r = v == Py_True ? 1 : v == Py_False ? 0 : PyObject_IsTrue(v);
    Py_DECREF(v);
    return r;
}

static inline double aget_d(PyObject *o, Attr *a, int *ok) /* a float (or int) attribute */
{
    PyObject *v = aget(o, a);
    double r;
    if (v == NULL) {
        *ok = 0;
        return 0.0;
    }
    r = PyFloat_CheckExact(v) ? PyFloat_AS_DOUBLE(v) : PyFloat_AsDouble(v);
    Py_DECREF(v);
    if (r == -1.0 && PyErr_Occurred()) *ok = 0;
    return r;
}

static inline int aset_d(PyObject *o, Attr *a, double v)
{
    PyObject *x = PyFloat_FromDouble(v);
    int r;
    if (x == NULL) return -1;
    r = aset(o, a, x);
    Py_DECREF(x);
    return r;
}

static inline int intern_attr(Attr *a)
{
    return (a->name = PyUnicode_InternFromString(a->s)) == NULL ? -1 : 0;
}

#define ATTR(n) static Attr A_##n = {#n, NULL, NULL, 0}

#endif
