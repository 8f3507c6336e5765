// QuaternionBase, the C base class of quaternio.Quaternion (quaternion_type.cpp).
#pragma once

#include <Python.h>

namespace qio {

// Adds the type to the module; 0 on success, -1 with a Python error.
int add_quaternion_base(PyObject* module);

}  // namespace qio
