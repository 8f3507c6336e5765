// The extension module quaternio._gufuncs: registers every row of the gufunc
// tables (algebra.cpp, rotation.cpp, conversions.cpp, euler.cpp; testing.cpp into the
// submodule _testing) as a NumPy gufunc, their single-item fast paths in the
// dict `single` (gufunc -> function, see single.hpp), take_conditions (the
// kernels' warning channel), QuaternionBase (quaternion_type.cpp) and
// DualQuaternionBase (dual_quaternion_type.cpp).
// Nothing else happens at import: NumPy itself is left unchanged.
#define PY_SSIZE_T_CLEAN
// This file imports NumPy's C API; the others use it (meson.build defines
// NO_IMPORT_ARRAY and the API table's name for every file).
#undef NO_IMPORT_ARRAY
#include <Python.h>
#include <numpy/ndarrayobject.h>
#include <numpy/ufuncobject.h>

#include <string>
#include <type_traits>

#include "dual_quaternion_type.hpp"
#include "quaternion_type.hpp"
#include "registry.hpp"

static_assert(std::is_same_v<qio::LoopFunction, PyUFuncGenericFunction>,
              "gufunc.hpp's loop type must match NumPy's");

namespace {

int add_row(PyObject* module, PyObject* single, qio::GufuncSpec& spec)
{
    spec.loop_data[0] = spec.loop_data[1] = &spec.data;
    PyObject* ufunc = PyUFunc_FromFuncAndDataAndSignature(spec.loops, spec.loop_data, spec.types, 2, spec.nin,
                                                          spec.nout, PyUFunc_None, spec.name, spec.doc, 0,
                                                          spec.signature());
    if (ufunc == nullptr) return -1;
    // Which entry of the loop's dimensions[1:] is each operand's first core
    // dimension, as NumPy numbered them in parsing the signature: the length
    // of a variable-length (Rows) operand is read from there.
    const auto* parsed = reinterpret_cast<PyUFuncObject*>(ufunc);
    for (int i = 0; i < spec.nin + spec.nout; ++i)
        spec.data.dim_index[i] = parsed->core_num_dims[i] > 0 ? parsed->core_dim_ixs[parsed->core_offsets[i]] : -1;
    PyObject* data = PyCapsule_New(&spec.data, nullptr, nullptr);
    PyObject* fast = data == nullptr ? nullptr : PyCFunction_New(&spec.single, data);
    Py_XDECREF(data);
    int status = fast == nullptr ? -1 : PyDict_SetItem(single, ufunc, fast);
    Py_XDECREF(fast);
    if (status == 0) status = PyModule_AddObjectRef(module, spec.name, ufunc);
    // Where pickle finds the gufunc again (NumPy 2.0's ufuncs have no __module__
    // to set: pickle then searches sys.modules, which finds it too).
    PyObject* module_name = status == 0 ? PyModule_GetNameObject(module) : nullptr;
    if (module_name != nullptr && PyObject_SetAttrString(ufunc, "__module__", module_name) < 0) {
        if (PyErr_ExceptionMatches(PyExc_AttributeError))
            PyErr_Clear();
        else
            status = -1;
    }
    if (status == 0 && module_name == nullptr) status = -1;
    Py_XDECREF(module_name);
    Py_DECREF(ufunc);
    return status;
}

// take_conditions(): the messages of the conditions the kernels reported in
// this thread since the last call (see kernels/common.hpp), and clears them;
// None when there are none (the common case, so it costs no allocation).
PyObject* take_conditions(PyObject*, PyObject*)
{
    const unsigned reported = qio::reported_conditions;
    qio::reported_conditions = 0;
    if (reported == 0) Py_RETURN_NONE;
    PyObject* messages = PyList_New(0);
    for (const auto& text : qio::condition_texts) {
        if (messages == nullptr || !(reported & text.condition)) continue;
        PyObject* message = PyUnicode_FromString(text.message);
        if (message == nullptr || PyList_Append(messages, message) < 0) Py_CLEAR(messages);
        Py_XDECREF(message);
    }
    return messages;
}

PyMethodDef module_methods[] = {
    {"take_conditions", take_conditions, METH_NOARGS,
     "take_conditions()\n--\n\nThe messages of the conditions reported in this thread since the last call "
     "(None if there are none); clears them."},
    {nullptr, nullptr, 0, nullptr},
};

// The module a table registers into: the extension itself or a new submodule.
// A submodule is also entered in sys.modules, so that it can be imported by
// name and its gufuncs pickled (Dask's distributed scheduler pickles them).
PyObject* table_module(PyObject* module, const qio::GufuncTable& table)
{
    if (table.module[0] == '\0') return Py_NewRef(module);
    PyObject* existing = PyObject_GetAttrString(module, table.module);
    if (existing != nullptr) return existing;
    if (!PyErr_ExceptionMatches(PyExc_AttributeError)) return nullptr;
    PyErr_Clear();
    const char* parent = PyModule_GetName(module);
    if (parent == nullptr) return nullptr;
    const std::string name = std::string(parent) + "." + table.module;
    PyObject* submodule = PyModule_New(name.c_str());
    if (submodule == nullptr || PyModule_AddObjectRef(module, table.module, submodule) < 0 ||
        PyDict_SetItemString(PyImport_GetModuleDict(), name.c_str(), submodule) < 0)
        Py_CLEAR(submodule);
    return submodule;
}

int exec_module(PyObject* module)
{
    PyObject* single = PyDict_New();
    if (single == nullptr) return -1;
    int status = PyModule_AddObjectRef(module, "single", single);
    for (const qio::GufuncTable* table :
         {&qio::algebra_gufuncs, &qio::rotation_gufuncs, &qio::conversion_gufuncs, &qio::euler_gufuncs,
          &qio::interpolation_gufuncs, &qio::kinematics_gufuncs, &qio::keyframes_gufuncs,
          &qio::estimation_gufuncs, &qio::symmetry_gufuncs, &qio::dual_gufuncs, &qio::testing_gufuncs}) {
        PyObject* target = status == 0 ? table_module(module, *table) : nullptr;
        if (target == nullptr) status = -1;
        for (std::size_t i = 0; status == 0 && i < table->count; ++i) status = add_row(target, single, table->rows[i]);
        Py_XDECREF(target);
    }
    Py_DECREF(single);
    if (status == 0) status = PyModule_AddFunctions(module, module_methods);
    if (status == 0) status = qio::add_quaternion_base(module);
    if (status == 0) status = qio::add_dual_quaternion_base(module);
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
