// Between entry.cpp (compiled for the baseline in every build of the core) and
// module.cpp (compiled for the build's target).
#pragma once

#include <Python.h>

namespace qio {

// The module definition of this build (module.cpp): PyModuleDef_Init of it.
PyObject* module_definition();

}  // namespace qio
