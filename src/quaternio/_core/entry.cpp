// The entry point of one build of the compiled core, and the CPU check that
// guards it. meson.build compiles the core once per instruction-set target
// (baseline; on x86-64 also x86-64-v3, AVX2 with FMA, and x86-64-v4, AVX-512)
// into the extension modules quaternio._gufuncs_<target>; quaternio/_gufuncs.py
// imports the one the CPU runs. This file alone is compiled for the baseline in
// every module, and PyInit checks the CPU before any code compiled for the
// target runs: importing a module the CPU cannot run (a pickle naming it, say)
// is an ImportError, never an illegal instruction. So it calls nothing that is
// compiled elsewhere in the module, and no C++ library code: only builtins,
// the C library and the Python and NumPy C API.
//
// Defined by meson.build: QIO_MODULE (the module's name, e.g. _gufuncs_x86_64_v3)
// and QIO_TARGET_NAME (its target, "x86-64-v3").
#define PY_SSIZE_T_CLEAN
// This file imports NumPy's C API for the module; the others use it (meson.build
// defines NO_IMPORT_ARRAY and the API table's name for every file).
#undef NO_IMPORT_ARRAY
#include <Python.h>
#include <numpy/ndarrayobject.h>

#include "cpu.hpp"
#include "entry.hpp"

#define QIO_CONCATENATE(a, b) a##b
#define QIO_INIT_NAME(module) QIO_CONCATENATE(PyInit_, module)

PyMODINIT_FUNC QIO_INIT_NAME(QIO_MODULE)(void)
{
    if (!qio::cpu_runs(QIO_TARGET_NAME)) {
        PyErr_SetString(PyExc_ImportError, "this build of quaternio's core is compiled for " QIO_TARGET_NAME
                                           ", which this CPU does not support; import quaternio, which "
                                           "picks the build the CPU runs");
        return nullptr;
    }
    import_array();
    return qio::module_definition();
}
