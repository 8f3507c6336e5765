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

// The general-case methods of the Python subclass.
enum Method { MUL, RMUL, TRUEDIV, RTRUEDIV, ROTATE, METHOD_COUNT };
GeneralMethods<METHOD_COUNT> general = {{"_mul", "_rmul", "_truediv", "_rtruediv", "_rotate"}};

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
    QuaternionObject* p = QuaternionObject::of(a);
    QuaternionObject* q = QuaternionObject::of(b);
    // Only for quaternio.Quaternion itself (see is_public_class).
    if (p != nullptr && q != nullptr && p->type != 0 && p->type == q->type && QuaternionObject::is_public_class(a)) {
        PyObject* r = p->type == NPY_DOUBLE ? binary<double>(p, q, divide) : binary<float>(p, q, divide);
        if (r != nullptr || PyErr_Occurred()) return r;
    }
    if (p != nullptr) return general.call(a, divide ? TRUEDIV : MUL, b);
    return general.call(b, divide ? RTRUEDIV : RMUL, a);
}

PyObject* nb_multiply(PyObject* a, PyObject* b) { return product(a, b, false); }
PyObject* nb_true_divide(PyObject* a, PyObject* b) { return product(a, b, true); }

template <class T> PyObject* rotate_single(QuaternionObject* self, PyObject* v)
{
    Vec3<T> vec;
    if (!read_vector(v, vec)) return nullptr;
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
    return general.call(o, ROTATE, v);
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
    if (general.intern() < 0) return -1;
    if (PyType_Ready(&quaternion_base_type) < 0) return -1;
    QuaternionObject::base_class = &quaternion_base_type;
    return PyModule_AddObjectRef(module, "QuaternionBase", reinterpret_cast<PyObject*>(&quaternion_base_type));
}

}  // namespace qio
