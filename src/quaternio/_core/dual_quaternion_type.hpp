// DualQuaternionBase, the C base class of quaternio.DualQuaternion (dual_quaternion_type.cpp).
#pragma once

#include <Python.h>

namespace qio {

// Adds the type to the module; 0 on success, -1 with a Python error.
int add_dual_quaternion_base(PyObject* module);

}  // namespace qio
