// One build of the compiled core, the extension module quaternio._gufuncs_<target>
// (entry.cpp has its entry point; quaternio/_gufuncs.py imports the build the
// CPU runs and is the module the package sees, quaternio._gufuncs): registers
// every row of the gufunc tables (algebra.cpp, rotation.cpp, ...; testing.cpp
// into the submodule _testing) as a NumPy gufunc, their single-item fast paths
// in the dict `single` (gufunc -> function, see single.hpp), take_conditions
// (the kernels' warning channel), QuaternionBase (quaternion_type.cpp),
// DualQuaternionBase (dual_quaternion_type.cpp), and the build's target,
// cpu_target.
// Nothing else happens at import: NumPy itself is left unchanged.
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <numpy/ndarrayobject.h>
#include <numpy/ufuncobject.h>

#include <string>
#include <type_traits>

#include "dual_quaternion_type.hpp"
#include "entry.hpp"
#include "quaternion_type.hpp"
#include "registry.hpp"

static_assert(std::is_same_v<qio::LoopFunction, PyUFuncGenericFunction>,
              "gufunc.hpp's loop type must match NumPy's");

#define QIO_STRING(x) #x
#define QIO_TEXT(x) QIO_STRING(x)

namespace {

// The name the package knows the core by, whichever build it is: gufuncs and
// submodules are named after it, so that a pickle of a gufunc names
// quaternio._gufuncs, and loads on any machine the build that machine runs.
constexpr const char* public_name = "quaternio._gufuncs";

int add_row(PyObject* module, const std::string& module_name, PyObject* single, qio::GufuncSpec& spec)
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
    // to set: pickle then searches sys.modules, where quaternio._gufuncs, which
    // was imported first, comes before this build).
    PyObject* name = status == 0 ? PyUnicode_FromString(module_name.c_str()) : nullptr;
    if (name != nullptr && PyObject_SetAttrString(ufunc, "__module__", name) < 0) {
        if (PyErr_ExceptionMatches(PyExc_AttributeError))
            PyErr_Clear();
        else
            status = -1;
    }
    if (status == 0 && name == nullptr) status = -1;
    Py_XDECREF(name);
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

// The public name of the module a table registers into: quaternio._gufuncs
// itself or a submodule of it.
std::string public_module_name(const qio::GufuncTable& table)
{
    return table.module[0] == '\0' ? std::string(public_name) : std::string(public_name) + "." + table.module;
}

// The module a table registers into: the extension itself or a new submodule.
// A submodule is also entered in sys.modules under its public name, so that it
// can be imported by name and its gufuncs pickled (Dask's distributed scheduler
// pickles them).
PyObject* table_module(PyObject* module, const qio::GufuncTable& table)
{
    if (table.module[0] == '\0') return Py_NewRef(module);
    PyObject* existing = PyObject_GetAttrString(module, table.module);
    if (existing != nullptr) return existing;
    if (!PyErr_ExceptionMatches(PyExc_AttributeError)) return nullptr;
    PyErr_Clear();
    const std::string name = public_module_name(table);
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
        for (std::size_t i = 0; status == 0 && i < table->count; ++i) status = add_row(target, public_module_name(*table), single, table->rows[i]);
        Py_XDECREF(target);
    }
    Py_DECREF(single);
    if (status == 0) status = PyModule_AddFunctions(module, module_methods);
    if (status == 0) status = PyModule_AddStringConstant(module, "cpu_target", QIO_TARGET_NAME);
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
    "quaternio." QIO_TEXT(QIO_MODULE),
    "One build of the compiled core of quaternio (for the CPU target in cpu_target): one NumPy gufunc per "
    "operation. Use the functions in quaternio.",
    0,
    nullptr,
    slots,
    nullptr,
    nullptr,
    nullptr,
};

}  // namespace

PyObject* qio::module_definition()
{
    // NumPy's ufunc API table is this file's own (it is the one file that uses
    // it); the array API table is shared, and entry.cpp imported it.
    import_umath();
    return PyModuleDef_Init(&module_def);
}
