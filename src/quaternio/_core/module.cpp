// The extension module quaternio._gufuncs: registers every row of the gufunc
// tables (algebra.cpp, rotation.cpp, conversions.cpp) as a NumPy gufunc, their
// single-item fast paths in the dict `single` (gufunc -> function, see
// single.hpp), and QuaternionBase (quaternion_type.cpp).
// Nothing else happens at import: NumPy itself is left unchanged.
#define PY_SSIZE_T_CLEAN
// This file imports NumPy's C API; the others use it (meson.build defines
// NO_IMPORT_ARRAY and the API table's name for every file).
#undef NO_IMPORT_ARRAY
#include <Python.h>
#include <numpy/ndarrayobject.h>
#include <numpy/ufuncobject.h>

#include <type_traits>

#include "quaternion_type.hpp"
#include "registry.hpp"

static_assert(std::is_same_v<qio::LoopFunction, PyUFuncGenericFunction>,
              "gufunc.hpp's loop type must match NumPy's");

namespace {

void* const no_loop_data[2] = {nullptr, nullptr};

int add_row(PyObject* module, PyObject* single, qio::GufuncSpec& spec)
{
    PyObject* ufunc = PyUFunc_FromFuncAndDataAndSignature(spec.loops, no_loop_data, spec.types, 2, spec.nin,
                                                          spec.nout, PyUFunc_None, spec.name, spec.doc, 0,
                                                          spec.signature);
    if (ufunc == nullptr) return -1;
    PyObject* fast = PyCFunction_New(&spec.single, nullptr);
    int status = fast == nullptr ? -1 : PyDict_SetItem(single, ufunc, fast);
    Py_XDECREF(fast);
    if (status == 0) status = PyModule_AddObjectRef(module, spec.name, ufunc);
    Py_DECREF(ufunc);
    return status;
}

int exec_module(PyObject* module)
{
    PyObject* single = PyDict_New();
    if (single == nullptr) return -1;
    int status = PyModule_AddObjectRef(module, "single", single);
    for (const qio::GufuncTable* table : {&qio::algebra_gufuncs, &qio::rotation_gufuncs, &qio::conversion_gufuncs}) {
        for (std::size_t i = 0; status == 0 && i < table->count; ++i) status = add_row(module, single, table->rows[i]);
    }
    Py_DECREF(single);
    if (status == 0) status = qio::add_quaternion_base(module);
    return status;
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
