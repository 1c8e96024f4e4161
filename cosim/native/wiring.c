/*
 * _wiring: the master's element copies between its components' port lists in one call,
 * the twin of cosim/master.py _copy (``for dst, i, src, j in plan: dst[i] = src[j]``):
 *
 *   copy(plan) -> None
 *       plan: a tuple of (dst list, index, src list, index); dst[index] = src[index] for
 *       each, in order (the same objects, as the Python assignment).  A plan entry that is
 *       not two lists with indices in range raises (TypeError / IndexError) before anything
 *       is copied.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <string.h>

static PyObject *copy(PyObject *mod, PyObject *plan)
{
    (void)mod;
    if (!PyTuple_CheckExact(plan)) {
        PyErr_SetString(PyExc_TypeError, "copy(plan: tuple of (dst, i, src, j))");
        return NULL;
    }
    const Py_ssize_t n = PyTuple_GET_SIZE(plan);
    for (Py_ssize_t k = 0; k < n; k++) { /* check the whole plan first */
        PyObject *e = PyTuple_GET_ITEM(plan, k);
        if (!PyTuple_CheckExact(e) || PyTuple_GET_SIZE(e) != 4 ||
            !PyList_CheckExact(PyTuple_GET_ITEM(e, 0)) ||
            !PyList_CheckExact(PyTuple_GET_ITEM(e, 2)) ||
            !PyLong_CheckExact(PyTuple_GET_ITEM(e, 1)) ||
            !PyLong_CheckExact(PyTuple_GET_ITEM(e, 3))) {
            PyErr_Format(PyExc_TypeError, "copy: plan entry %zd is not (list, int, list, int)", k);
            return NULL;
        }
        const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 1));
        const Py_ssize_t j = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 3));
        if (i < 0 || j < 0 || i >= PyList_GET_SIZE(PyTuple_GET_ITEM(e, 0)) ||
            j >= PyList_GET_SIZE(PyTuple_GET_ITEM(e, 2))) {
            PyErr_Clear();
            PyErr_Format(PyExc_IndexError, "copy: plan entry %zd is out of range", k);
            return NULL;
        }
    }
    for (Py_ssize_t k = 0; k < n; k++) {
        PyObject *e = PyTuple_GET_ITEM(plan, k);
        PyObject *dst = PyTuple_GET_ITEM(e, 0), *src = PyTuple_GET_ITEM(e, 2);
        const Py_ssize_t i = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 1));
        PyObject *v = PyList_GET_ITEM(src, PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 3)));
        PyObject *old = PyList_GET_ITEM(dst, i);
        Py_INCREF(v);
        PyList_SET_ITEM(dst, i, v);
        Py_DECREF(old);
    }
    Py_RETURN_NONE;
}

static PyObject *gather(PyObject *mod, PyObject *const *args, Py_ssize_t nargs)
{
    (void)mod;
    if (nargs != 2 || !PyTuple_CheckExact(args[0])) {
        PyErr_SetString(PyExc_TypeError, "gather(plan: tuple of (list, start, stop), out)");
        return NULL;
    }
    Py_buffer b;
    if (PyObject_GetBuffer(args[1], &b, PyBUF_WRITABLE | PyBUF_FORMAT) < 0) return NULL;
    PyObject *plan = args[0], *r = NULL;
    if (b.itemsize != sizeof(double) || b.format == NULL || strcmp(b.format, "d") != 0) {
        PyErr_SetString(PyExc_TypeError, "gather: out must hold doubles (array('d'))");
        goto done;
    }
    double *out = (double *)b.buf;
    const Py_ssize_t n_out = b.len / (Py_ssize_t)sizeof(double);
    Py_ssize_t pos = 0;
    for (Py_ssize_t k = 0; k < PyTuple_GET_SIZE(plan); k++) {
        PyObject *e = PyTuple_GET_ITEM(plan, k);
        if (!PyTuple_CheckExact(e) || PyTuple_GET_SIZE(e) != 3 ||
            !PyList_CheckExact(PyTuple_GET_ITEM(e, 0))) {
            PyErr_Format(PyExc_TypeError, "gather: plan entry %zd is not (list, start, stop)", k);
            goto done;
        }
        PyObject *src = PyTuple_GET_ITEM(e, 0);
        const Py_ssize_t a = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 1));
        const Py_ssize_t z = PyLong_AsSsize_t(PyTuple_GET_ITEM(e, 2));
        if (PyErr_Occurred()) goto done;
        if (a < 0 || z < a || z > PyList_GET_SIZE(src) || pos + (z - a) > n_out) {
            PyErr_Format(PyExc_IndexError, "gather: plan entry %zd does not fit", k);
            goto done;
        }
        for (Py_ssize_t j = a; j < z; j++) {
            PyObject *v = PyList_GET_ITEM(src, j);
            const double x = PyFloat_CheckExact(v) ? PyFloat_AS_DOUBLE(v) : PyFloat_AsDouble(v);
            if (x == -1.0 && PyErr_Occurred()) goto done;
            out[pos++] = x;
        }
    }
    if (pos != n_out) {
        PyErr_Format(PyExc_ValueError, "gather: %zd values for %zd places", pos, n_out);
        goto done;
    }
    r = Py_None;
done:
    PyBuffer_Release(&b);
    Py_XINCREF(r);
    return r;
}

static PyMethodDef methods[] = {
    {"copy", (PyCFunction)copy, METH_O, "the master's port copies (see the source)"},
    {"gather", (PyCFunction)(void (*)(void))gather, METH_FASTCALL,
     "the master's recorded sample (see the source)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_wiring", NULL, -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__wiring(void) { return PyModule_Create(&module); }
