// DualQuaternionBase: the storage of quaternio.DualQuaternion and the fast path
// of its hottest operations, so that composing two rigid motions or moving one
// point costs a C call, not a trip through NumPy.
//
// The storage (the array slot `_dq` of shape (..., 8), the inline single dual
// quaternion) is the template of value_object.hpp, as for QuaternionBase.
// `a * b` on two single dual quaternions of one dtype and `dq.transform(p)` on a
// single one and one point (read as Quaternion.rotate reads its vector) call
// the kernels of kernels/dual.hpp directly; everything else, including any call
// whose kernel raised an IEEE flag, goes to the Python methods `_mul`, `_rmul`
// and `_transform` of the Python subclass (src/quaternio/_dual_quaternion.py),
// which call the functions of quaternio.dual. This type adds no behaviour of
// its own, only speed.
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <numpy/arrayobject.h>

#include "dual_quaternion_type.hpp"
#include "kernels/dual.hpp"
#include "single.hpp"
#include "value_object.hpp"

namespace qio {
namespace {

using DualQuaternionObject = ValueObject<DualQuat>;

// The general-case methods of the Python subclass.
enum Method { MUL, RMUL, TRANSFORM, METHOD_COUNT };
GeneralMethods<METHOD_COUNT> general = {{"_mul", "_rmul", "_transform"}};

char array_slot_name[] = "_dq";
PyGetSetDef getset[] = {
    {array_slot_name, DualQuaternionObject::get_array, DualQuaternionObject::set_array,
     "The read-only float array of shape (..., 8), set once.", array_slot_name},
    {nullptr, nullptr, nullptr, nullptr, nullptr},
};

// ---------------------------------------------------------------- operators

// dual::mul on two single dual quaternions of one dtype; nullptr when the
// kernel raised a flag (the Python method then recomputes it and NumPy reports it).
template <class T> PyObject* compose(DualQuaternionObject* a, DualQuaternionObject* b)
{
    DualQuat<T> x = a->inline_value<T>(), y = b->inline_value<T>(), r;
    if (!run_quietly(dual::mul<T>, x, y, r)) return nullptr;
    return DualQuaternionObject::new_single(Py_TYPE(a), r);
}

PyObject* nb_multiply(PyObject* a, PyObject* b)
{
    DualQuaternionObject* p = DualQuaternionObject::of(a);
    DualQuaternionObject* q = DualQuaternionObject::of(b);
    if (p != nullptr && q != nullptr && p->type != 0 && p->type == q->type &&
        DualQuaternionObject::is_public_class(a)) {
        PyObject* r = p->type == NPY_DOUBLE ? compose<double>(p, q) : compose<float>(p, q);
        if (r != nullptr || PyErr_Occurred()) return r;
    }
    if (p != nullptr) return general.call(a, MUL, b);
    return general.call(b, RMUL, a);
}

template <class T> PyObject* transform_single(DualQuaternionObject* self, PyObject* point)
{
    Vec3<T> p;
    if (!read_vector(point, p)) return nullptr;
    DualQuat<T> dq = self->inline_value<T>();
    Vec3<T> r;
    if (!run_quietly(dual::transform<T>, dq, p, r)) return nullptr;
    return new_result(r);
}

PyObject* method_transform(PyObject* o, PyObject* points)
{
    auto* self = reinterpret_cast<DualQuaternionObject*>(o);
    PyObject* r = nullptr;
    if (self->type == NPY_DOUBLE) r = transform_single<double>(self, points);
    if (self->type == NPY_FLOAT) r = transform_single<float>(self, points);
    if (r != nullptr || PyErr_Occurred()) return r;
    return general.call(o, TRANSFORM, points);
}

PyMethodDef methods[] = {
    {"transform", method_transform, METH_O,
     "transform($self, points, /)\n--\n\n"
     "Move points by the rigid motion: ``R p + t``; see :func:`quaternio.dual.transform`.\n\n"
     "Parameters\n----------\npoints : array_like, shape (..., 3)\n"
     "    Broadcasts against the batch of motions.\n\n"
     "Returns\n-------\nndarray, shape (..., 3)\n"},
    {nullptr, nullptr, 0, nullptr},
};

PyNumberMethods number_methods = [] {
    PyNumberMethods n{};
    n.nb_multiply = nb_multiply;
    return n;
}();

PyTypeObject dual_quaternion_base_type = [] {
    PyTypeObject t = DualQuaternionObject::base_type(
        "quaternio._gufuncs.DualQuaternionBase",
        "The C storage and fast operators of quaternio.DualQuaternion; use DualQuaternion.", getset);
    t.tp_as_number = &number_methods;
    t.tp_methods = methods;
    return t;
}();

}  // namespace

int add_dual_quaternion_base(PyObject* module)
{
    if (general.intern() < 0) return -1;
    if (PyType_Ready(&dual_quaternion_base_type) < 0) return -1;
    DualQuaternionObject::base_class = &dual_quaternion_base_type;
    return PyModule_AddObjectRef(module, "DualQuaternionBase",
                                 reinterpret_cast<PyObject*>(&dual_quaternion_base_type));
}

}  // namespace qio
