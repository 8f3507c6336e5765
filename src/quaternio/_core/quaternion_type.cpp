// QuaternionBase: the storage of quaternio.Quaternion and the fast path of its
// hottest operators, so that one quaternion times another costs a C call, not
// a trip through NumPy.
//
// The storage itself (the array slot, the inline single quaternion) is the
// template of value_object.hpp. `p * q`, `p / q` and `q.rotate(v)` on single
// quaternions (and one vector) call the kernels of kernels/ directly, as single.hpp does for the module
// functions; everything else, including any call whose kernel raised an IEEE
// flag, goes to the Python methods `_mul`, `_rmul`, `_truediv`, `_rtruediv` and
// `_rotate` of the Python subclass, which call the module functions. The
// subclass (src/quaternio/_quaternion.py) is the whole public interface; this
// type adds no behaviour of its own, only speed.
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <numpy/arrayobject.h>

#include <cfenv>

#include "quaternion_type.hpp"
#include "kernels/rotation.hpp"
#include "single.hpp"
#include "value_object.hpp"

namespace qio {
namespace {

using QuaternionObject = ValueObject<Quat>;

PyTypeObject* base_type = nullptr;  // set by add_quaternion_base

QuaternionObject* as_quaternion(PyObject* o)
{
    return PyObject_TypeCheck(o, base_type) ? reinterpret_cast<QuaternionObject*>(o) : nullptr;
}

// The general-case methods of the Python subclass, by name (interned at import).
enum Method { MUL, RMUL, TRUEDIV, RTRUEDIV, ROTATE, METHOD_COUNT };
const char* const method_names[METHOD_COUNT] = {"_mul", "_rmul", "_truediv", "_rtruediv", "_rotate"};
PyObject* method_name_objects[METHOD_COUNT] = {};

PyObject* call_method(PyObject* self, Method method, PyObject* arg)
{
    return PyObject_CallMethodOneArg(self, method_name_objects[method], arg);
}

char array_slot_name[] = "_q";
PyGetSetDef getset[] = {
    {array_slot_name, QuaternionObject::get_array, QuaternionObject::set_array,
     "The read-only float array of shape (..., 4), set once.", array_slot_name},
    {nullptr, nullptr, nullptr, nullptr, nullptr},
};

// ---------------------------------------------------------------- operators

// Kernel(p, q, r) on two single quaternions of one dtype; nullptr when the fast
// path does not apply (the caller then goes to the Python method).
template <class T> PyObject* binary(QuaternionObject* p, QuaternionObject* q, bool divide)
{
    Quat<T> a = p->inline_value<T>(), b = q->inline_value<T>(), r;
    const bool quiet = divide ? run_quietly(
                                    [](const Quat<T>& x, const Quat<T>& y, Quat<T>& xy) {
                                        Quat<T> y_inv;
                                        inv(y, y_inv);
                                        mul(x, y_inv, xy);
                                    },
                                    a, b, r)
                              : run_quietly(mul<T>, a, b, r);
    if (!quiet) return nullptr;  // the Python method recomputes it and NumPy reports it
    return QuaternionObject::new_single(Py_TYPE(p), r);
}

PyObject* product(PyObject* a, PyObject* b, bool divide)
{
    QuaternionObject* p = as_quaternion(a);
    QuaternionObject* q = as_quaternion(b);
    // Only for quaternio.Quaternion itself (QuaternionBase's direct subclass):
    // its Python methods return a Quaternion whatever the operands' class, so a
    // user's subclass takes them, and keeps its own __new__ and __init__ in play.
    if (p != nullptr && q != nullptr && p->type != 0 && p->type == q->type && Py_TYPE(a)->tp_base == base_type) {
        PyObject* r = p->type == NPY_DOUBLE ? binary<double>(p, q, divide) : binary<float>(p, q, divide);
        if (r != nullptr || PyErr_Occurred()) return r;
    }
    if (p != nullptr) return call_method(a, divide ? TRUEDIV : MUL, b);
    return call_method(b, divide ? RTRUEDIV : RMUL, a);
}

PyObject* nb_multiply(PyObject* a, PyObject* b) { return product(a, b, false); }
PyObject* nb_true_divide(PyObject* a, PyObject* b) { return product(a, b, true); }

// One vector as the object layer would convert it for a float64 quaternion: a
// list or tuple of three Python floats or ints. (An ndarray goes through read_item.)
bool read_sequence(PyObject* v, Vec3<double>& out)
{
    if (!(PyList_CheckExact(v) || PyTuple_CheckExact(v)) || PySequence_Fast_GET_SIZE(v) != 3) return false;
    double c[3];
    for (Py_ssize_t i = 0; i < 3; ++i) {
        PyObject* item = PySequence_Fast_GET_ITEM(v, i);
        if (PyFloat_CheckExact(item)) {
            c[i] = PyFloat_AS_DOUBLE(item);
        } else if (PyLong_CheckExact(item)) {
            int overflow = 0;
            const long long n = PyLong_AsLongLongAndOverflow(item, &overflow);
            // Beyond 2^53 the conversion could round differently from NumPy's.
            if (overflow != 0 || n > (1LL << 53) || n < -(1LL << 53)) return false;
            c[i] = double(n);
        } else {
            return false;
        }
    }
    out = {c[0], c[1], c[2]};
    return true;
}

template <class T> PyObject* rotate_single(QuaternionObject* self, PyObject* v)
{
    Vec3<T> vec;
    bool read = read_item(v, vec);
    if constexpr (std::is_same_v<T, double>) read = read || read_sequence(v, vec);
    if (!read) return nullptr;
    Quat<T> q = self->inline_value<T>();
    Vec3<T> r;
    if (!run_quietly(rotate<T>, q, vec, r)) return nullptr;
    return new_result(r);
}

PyObject* method_rotate(PyObject* o, PyObject* v)
{
    auto* self = reinterpret_cast<QuaternionObject*>(o);
    PyObject* r = nullptr;
    if (self->type == NPY_DOUBLE) r = rotate_single<double>(self, v);
    if (self->type == NPY_FLOAT) r = rotate_single<float>(self, v);
    if (r != nullptr || PyErr_Occurred()) return r;
    return call_method(o, ROTATE, v);
}

PyMethodDef methods[] = {
    {"rotate", method_rotate, METH_O,
     "rotate($self, v, /)\n--\n\n"
     "Rotate vectors: ``q v q⁻¹``; see :func:`quaternio.rotate`.\n\n"
     "Parameters\n----------\nv : array_like, shape (..., 3)\n"
     "    Broadcasts against the batch of quaternions.\n\n"
     "Returns\n-------\nndarray, shape (..., 3)\n"},
    {nullptr, nullptr, 0, nullptr},
};

PyNumberMethods number_methods = [] {
    PyNumberMethods n{};
    n.nb_multiply = nb_multiply;
    n.nb_true_divide = nb_true_divide;
    return n;
}();

PyTypeObject quaternion_base_type = [] {
    PyTypeObject t = QuaternionObject::base_type(
        "quaternio._gufuncs.QuaternionBase",
        "The C storage and fast operators of quaternio.Quaternion; use Quaternion.", getset);
    t.tp_as_number = &number_methods;
    t.tp_methods = methods;
    return t;
}();

}  // namespace

int add_quaternion_base(PyObject* module)
{
    for (int m = 0; m < METHOD_COUNT; ++m) {
        if (method_name_objects[m] == nullptr) method_name_objects[m] = PyUnicode_InternFromString(method_names[m]);
        if (method_name_objects[m] == nullptr) return -1;
    }
    if (PyType_Ready(&quaternion_base_type) < 0) return -1;
    base_type = &quaternion_base_type;
    return PyModule_AddObjectRef(module, "QuaternionBase", reinterpret_cast<PyObject*>(&quaternion_base_type));
}

}  // namespace qio
