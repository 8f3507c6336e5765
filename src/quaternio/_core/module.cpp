// The extension module quaternio._gufuncs: registers every row of the gufunc
// tables (algebra.cpp, rotation.cpp, conversions.cpp) as a NumPy gufunc.
// Nothing else happens at import: NumPy itself is left unchanged.
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <numpy/ndarrayobject.h>
#include <numpy/ufuncobject.h>

#include <type_traits>

#include "gufunc.hpp"

static_assert(std::is_same_v<qio::LoopFunction, PyUFuncGenericFunction>,
              "gufunc.hpp's loop type must match NumPy's");

namespace {

void* const no_loop_data[2] = {nullptr, nullptr};

int add_table(PyObject* module, const qio::GufuncTable& table)
{
    for (std::size_t i = 0; i < table.count; ++i) {
        qio::GufuncSpec& spec = table.rows[i];
        PyObject* ufunc = PyUFunc_FromFuncAndDataAndSignature(
            spec.loops, no_loop_data, spec.types, 2, spec.nin, spec.nout, PyUFunc_None, spec.name,
            spec.doc, 0, spec.signature);
        if (ufunc == nullptr) return -1;
        const int added = PyModule_AddObjectRef(module, spec.name, ufunc);
        Py_DECREF(ufunc);
        if (added < 0) return -1;
    }
    return 0;
}

int exec_module(PyObject* module)
{
    for (const qio::GufuncTable* table : {&qio::algebra_gufuncs, &qio::rotation_gufuncs, &qio::conversion_gufuncs}) {
        if (add_table(module, *table) < 0) return -1;
    }
    return 0;
}

PyModuleDef_Slot slots[] = {
    {Py_mod_exec, reinterpret_cast<void*>(exec_module)},
    {0, nullptr},
};

PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT,
    "quaternio._gufuncs",
    "The compiled core of quaternio: one NumPy gufunc per operation. Use the functions in quaternio.",
    0,
    nullptr,
    slots,
    nullptr,
    nullptr,
    nullptr,
};

}  // namespace

PyMODINIT_FUNC PyInit__gufuncs(void)
{
    import_array();
    import_umath();
    return PyModuleDef_Init(&module_def);
}
