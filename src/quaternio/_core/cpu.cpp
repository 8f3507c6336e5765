// The extension module quaternio._cpu: which builds of the core there are and
// which of them this CPU runs, read by quaternio/_gufuncs.py before it imports
// one. Compiled for the baseline. QIO_COMPILED_TARGETS (from meson.build) lists
// the builds, lowest first, separated by commas.
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "cpu.hpp"

namespace {

// The targets of QIO_COMPILED_TARGETS for which keep(name) holds, as a tuple.
template <class Keep> PyObject* targets_where(Keep keep)
{
    char names[] = QIO_COMPILED_TARGETS;
    PyObject* result = PyList_New(0);
    for (char* name = names; result != nullptr && *name != '\0';) {
        char* end = std::strchr(name, ',');
        if (end != nullptr) *end = '\0';
        if (keep(name)) {
            PyObject* text = PyUnicode_FromString(name);
            if (text == nullptr || PyList_Append(result, text) < 0) Py_CLEAR(result);
            Py_XDECREF(text);
        }
        name = end == nullptr ? name + std::strlen(name) : end + 1;
    }
    PyObject* tuple = result == nullptr ? nullptr : PyList_AsTuple(result);
    Py_XDECREF(result);
    return tuple;
}

PyObject* compiled_targets(PyObject*, PyObject*)
{
    return targets_where([](const char*) { return true; });
}

PyObject* supported_targets(PyObject*, PyObject*) { return targets_where(qio::cpu_runs); }

PyMethodDef methods[] = {
    {"compiled_targets", compiled_targets, METH_NOARGS,
     "compiled_targets()\n--\n\nThe instruction-set targets the core is compiled for, lowest first."},
    {"supported_targets", supported_targets, METH_NOARGS,
     "supported_targets()\n--\n\nThe targets of compiled_targets() that this CPU runs, lowest first."},
    {nullptr, nullptr, 0, nullptr},
};

PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "quaternio._cpu", "Which builds of quaternio's core this CPU runs.", 0, methods,
    nullptr, nullptr, nullptr, nullptr,
};

}  // namespace

PyMODINIT_FUNC PyInit__cpu(void) { return PyModuleDef_Init(&module_def); }
