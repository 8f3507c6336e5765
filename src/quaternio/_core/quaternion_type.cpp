// QuaternionBase: the storage of quaternio.Quaternion and the fast path of its
// hottest operators, so that one quaternion times another costs a C call, not
// a trip through NumPy.
//
// A batch is held as its read-only (..., 4) array. A single quaternion is held
// inline as four numbers, and its array is made only when asked for (then kept).
// `p * q`, `p / q` and `q.rotate(v)` on single quaternions (and one vector) call
// the kernels of kernels.hpp directly, as single.hpp does for the module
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
#include "single.hpp"

namespace qio {
namespace {

struct QuaternionObject {
    PyObject_HEAD
    PyObject* array;  // the read-only (..., 4) array; nullptr for a single one until asked for
    int type;         // NPY_DOUBLE or NPY_FLOAT: a single quaternion, held in `value`; 0: a batch
    union {
        Quat<double> d;
        Quat<float> f;
    } value;
};

PyTypeObject* base_type = nullptr;  // set by add_quaternion_base

QuaternionObject* as_quaternion(PyObject* o)
{
    return PyObject_TypeCheck(o, base_type) ? reinterpret_cast<QuaternionObject*>(o) : nullptr;
}

template <class T> Quat<T>& inline_value(QuaternionObject* q)
{
    if constexpr (std::is_same_v<T, double>)
        return q->value.d;
    else
        return q->value.f;
}

// A new single quaternion of `type` (the operands' Python type) holding r.
template <class T> PyObject* new_single(PyTypeObject* type, const Quat<T>& r)
{
    auto* q = reinterpret_cast<QuaternionObject*>(type->tp_alloc(type, 0));
    if (q == nullptr) return nullptr;
    q->array = nullptr;
    q->type = npy_type_of<T>();
    inline_value<T>(q) = r;
    return reinterpret_cast<PyObject*>(q);
}

// The general-case methods of the Python subclass, by name (interned at import).
enum Method { MUL, RMUL, TRUEDIV, RTRUEDIV, ROTATE, METHOD_COUNT };
const char* const method_names[METHOD_COUNT] = {"_mul", "_rmul", "_truediv", "_rtruediv", "_rotate"};
PyObject* method_name_objects[METHOD_COUNT] = {};

PyObject* call_method(PyObject* self, Method method, PyObject* arg)
{
    return PyObject_CallMethodOneArg(self, method_name_objects[method], arg);
}

// ---------------------------------------------------------------- storage

PyObject* get_array(PyObject* o, void*)
{
    auto* self = reinterpret_cast<QuaternionObject*>(o);
    if (self->array == nullptr) {
        if (self->type == 0) {
            PyErr_SetString(PyExc_AttributeError, "_q");  // never initialised, as an empty slot
            return nullptr;
        }
        npy_intp four = 4;
        PyObject* owner = PyArray_SimpleNew(1, &four, self->type);
        if (owner == nullptr) return nullptr;
        auto* data = PyArray_BYTES(reinterpret_cast<PyArrayObject*>(owner));
        if (self->type == NPY_DOUBLE)
            Layout<Quat<double>>::store<true>(data, nullptr, self->value.d);
        else
            Layout<Quat<float>>::store<true>(data, nullptr, self->value.f);
        // As _frozen() in _quaternion.py: a read-only view of a read-only array,
        // which no one can make writeable again.
        PyArray_CLEARFLAGS(reinterpret_cast<PyArrayObject*>(owner), NPY_ARRAY_WRITEABLE);
        PyObject* view = PyArray_View(reinterpret_cast<PyArrayObject*>(owner), nullptr, nullptr);
        Py_DECREF(owner);
        if (view == nullptr) return nullptr;
        PyArray_CLEARFLAGS(reinterpret_cast<PyArrayObject*>(view), NPY_ARRAY_WRITEABLE);
        self->array = view;
    }
    Py_INCREF(self->array);
    return self->array;
}

// Set once by the subclass's constructor, with a frozen float array of shape (..., 4).
int set_array(PyObject* o, PyObject* value, void*)
{
    auto* self = reinterpret_cast<QuaternionObject*>(o);
    if (value == nullptr) {
        PyErr_SetString(PyExc_AttributeError, "cannot delete _q");
        return -1;
    }
    auto* array = reinterpret_cast<PyArrayObject*>(value);
    const int type = PyArray_Check(value) ? PyArray_TYPE(array) : -1;
    // Read-only too: the inline copy of a single quaternion must not go stale.
    if ((type != NPY_DOUBLE && type != NPY_FLOAT) || PyArray_NDIM(array) < 1 ||
        PyArray_DIMS(array)[PyArray_NDIM(array) - 1] != 4 || !PyArray_ISNOTSWAPPED(array) ||
        !PyArray_ISALIGNED(array) || PyArray_ISWRITEABLE(array)) {
        PyErr_SetString(PyExc_TypeError,
                        "_q must be a read-only native float32 or float64 array of shape (..., 4)");
        return -1;
    }
    self->type = 0;
    if (PyArray_NDIM(array) == 1) {
        const char* data = PyArray_BYTES(array);
        const npy_intp* strides = PyArray_STRIDES(array);
        if (type == NPY_DOUBLE)
            self->value.d = Layout<Quat<double>>::load<false>(data, strides);
        else
            self->value.f = Layout<Quat<float>>::load<false>(data, strides);
        self->type = type;
    }
    Py_INCREF(value);
    Py_XSETREF(self->array, value);
    return 0;
}

PyGetSetDef getset[] = {
    {"_q", get_array, set_array, "The read-only float array of shape (..., 4).", nullptr},
    {nullptr, nullptr, nullptr, nullptr, nullptr},
};

void dealloc(PyObject* o)
{
    auto* self = reinterpret_cast<QuaternionObject*>(o);
    Py_CLEAR(self->array);
    Py_TYPE(o)->tp_free(o);
}

// ---------------------------------------------------------------- operators

// Kernel(p, q, r) on two single quaternions of one dtype; nullptr when the fast
// path does not apply (the caller then goes to the Python method).
template <class T> PyObject* binary(QuaternionObject* p, QuaternionObject* q, bool divide)
{
    Quat<T> a = inline_value<T>(p), b = inline_value<T>(q), r;
    const bool quiet = divide ? run_quietly(
                                    [](const Quat<T>& x, const Quat<T>& y, Quat<T>& xy) {
                                        Quat<T> y_inv;
                                        inv(y, y_inv);
                                        mul(x, y_inv, xy);
                                    },
                                    a, b, r)
                              : run_quietly(mul<T>, a, b, r);
    if (!quiet) return nullptr;  // the Python method recomputes it and NumPy reports it
    return new_single(Py_TYPE(p), r);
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
    Quat<T> q = inline_value<T>(self);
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
     "rotate(v)\n--\n\n"
     "``q v q⁻¹`` for vectors ``v`` of shape ``(..., 3)``; see :func:`quaternio.rotate`."},
    {nullptr, nullptr, 0, nullptr},
};

// QuaternionBase is a base class only: its operators call methods that the
// Python subclass defines.
PyObject* new_object(PyTypeObject* type, PyObject*, PyObject*)
{
    if (type == base_type) {
        PyErr_SetString(PyExc_TypeError, "QuaternionBase is not instantiable; use quaternio.Quaternion");
        return nullptr;
    }
    return type->tp_alloc(type, 0);
}

PyNumberMethods number_methods = [] {
    PyNumberMethods n{};
    n.nb_multiply = nb_multiply;
    n.nb_true_divide = nb_true_divide;
    return n;
}();

PyTypeObject quaternion_base_type = [] {
    PyTypeObject t{};  // the fields not set below are zero, as PyVarObject_HEAD_INIT would leave them
    Py_SET_REFCNT(reinterpret_cast<PyObject*>(&t), 1);
    t.tp_name = "quaternio._gufuncs.QuaternionBase";
    t.tp_basicsize = sizeof(QuaternionObject);
    t.tp_dealloc = dealloc;
    t.tp_as_number = &number_methods;
    t.tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE;
    t.tp_doc = "The C storage and fast operators of quaternio.Quaternion; use Quaternion.";
    t.tp_methods = methods;
    t.tp_getset = getset;
    t.tp_new = new_object;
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
