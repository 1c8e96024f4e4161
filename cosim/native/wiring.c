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

static PyMethodDef methods[] = {
    {"copy", (PyCFunction)copy, METH_O, "the master's port copies (see the source)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_wiring", NULL, -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__wiring(void) { return PyModule_Create(&module); }
