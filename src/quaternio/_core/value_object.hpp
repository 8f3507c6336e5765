// The C storage of quaternio's value objects (Quaternion over (..., 4),
// DualQuaternion over (..., 8)): a template over the item type, so that each
// object type adds only its fast operators (quaternion_type.cpp,
// dual_quaternion_type.cpp), and what those share: the call of the Python
// subclass's general-case methods and the reading of a vector operand.
//
// An object holds one read-only float array of shape (..., N) (N the item's
// component count: 4 for Quat). A single item is also held inline, as N
// numbers, and its array is made only when first asked for (then kept), so
// the fast operators read and write plain values. The array is set once, by
// the Python constructor; a single item's lies over an immutable bytes object,
// so the inline copy can never go stale, and a batch's owns its memory through
// a chain of read-only arrays.
#pragma once

#include <Python.h>
#include <numpy/arrayobject.h>

#include <type_traits>

#include "gufunc.hpp"
#include "single.hpp"

namespace qio {

template <template <class> class Item> struct ValueObject {
    PyObject_HEAD
    PyObject* array;  // the read-only (..., N) array; nullptr for a single one until asked for
    int type;         // NPY_DOUBLE or NPY_FLOAT: a single item, held in `value`; 0: a batch (or unset)
    union {
        Item<double> d;
        Item<float> f;
    } value;

    static constexpr npy_intp components = Layout<Item<double>>::size / npy_intp(sizeof(double));

    // The C base type, once it is ready (set by the add_*_base function that readies it).
    static inline PyTypeObject* base_class = nullptr;

    // o as this storage, or nullptr for an object of another type.
    static ValueObject* of(PyObject* o)
    {
        return PyObject_TypeCheck(o, base_class) ? reinterpret_cast<ValueObject*>(o) : nullptr;
    }

    // Whether the fast operators may answer for o: only for the public Python
    // class itself (the C base's direct subclass). Its Python methods return
    // that class whatever the operands' class, so a user's subclass takes them,
    // and keeps its own __new__ and __init__ in play.
    static bool is_public_class(PyObject* o) { return Py_TYPE(o)->tp_base == base_class; }

    template <class T> Item<T>& inline_value()
    {
        if constexpr (std::is_same_v<T, double>)
            return value.d;
        else
            return value.f;
    }

    bool is_set() const { return array != nullptr || type != 0; }

    // A new single object of Python type `cls` holding r.
    template <class T> static PyObject* new_single(PyTypeObject* cls, const Item<T>& r)
    {
        auto* o = reinterpret_cast<ValueObject*>(cls->tp_alloc(cls, 0));
        if (o == nullptr) return nullptr;
        o->array = nullptr;
        o->type = npy_type_of<T>();
        o->template inline_value<T>() = r;
        return reinterpret_cast<PyObject*>(o);
    }

    // ---------------------------------------------------------------- the array slot

    static PyObject* get_array(PyObject* o, void* name)
    {
        auto* self = reinterpret_cast<ValueObject*>(o);
        if (self->array == nullptr) {
            if (self->type == 0) {
                PyErr_SetString(PyExc_AttributeError, static_cast<const char*>(name));  // as an empty slot
                return nullptr;
            }
            // The array's memory is an immutable bytes object: a flag alone could
            // be set back by whoever reaches the memory's owner (array.base).
            const Py_ssize_t itemsize = Py_ssize_t(self->type == NPY_DOUBLE ? sizeof(double) : sizeof(float));
            PyObject* memory = PyBytes_FromStringAndSize(nullptr, components * itemsize);
            if (memory == nullptr) return nullptr;
            char* data = PyBytes_AS_STRING(memory);  // still private: filled before anyone sees it
            if (self->type == NPY_DOUBLE)
                Layout<Item<double>>::template store<true>(data, nullptr, self->value.d);
            else
                Layout<Item<float>>::template store<true>(data, nullptr, self->value.f);
            PyObject* array = PyArray_FromBuffer(memory, PyArray_DescrFromType(self->type), components, 0);
            Py_DECREF(memory);  // the array holds it as its base
            if (array == nullptr) return nullptr;
            self->array = array;
        }
        return Py_NewRef(self->array);
    }

    // Where an array's memory comes from, through a chain of read-only views:
    // an immutable bytes object (what a single item needs: its inline copy must
    // never go stale), an array that owns it (enough for a batch, which has no
    // copy; its owner's flag could be set back only by reaching into .base), or
    // anything else (writeable, or a buffer someone else may write).
    enum class Memory { immutable, owned, foreign };
    static Memory memory_of(PyArrayObject* array)
    {
        for (;;) {
            if (PyArray_ISWRITEABLE(array)) return Memory::foreign;
            PyObject* base = PyArray_BASE(array);
            if (base == nullptr) return PyArray_CHKFLAGS(array, NPY_ARRAY_OWNDATA) ? Memory::owned : Memory::foreign;
            if (PyBytes_CheckExact(base)) return Memory::immutable;
            if (!PyArray_Check(base)) return Memory::foreign;
            array = reinterpret_cast<PyArrayObject*>(base);
        }
    }

    // Set once by the Python constructor, with a frozen float array of shape (..., N).
    static int set_array(PyObject* o, PyObject* value, void* name)
    {
        auto* self = reinterpret_cast<ValueObject*>(o);
        if (value == nullptr) {
            PyErr_Format(PyExc_AttributeError, "cannot delete %s", static_cast<const char*>(name));
            return -1;
        }
        if (self->is_set()) {
            PyErr_Format(PyExc_AttributeError, "%s is set once, when the object is made; it is immutable",
                         static_cast<const char*>(name));
            return -1;
        }
        auto* array = reinterpret_cast<PyArrayObject*>(value);
        const int type = PyArray_Check(value) ? PyArray_TYPE(array) : -1;
        const bool shaped = (type == NPY_DOUBLE || type == NPY_FLOAT) && PyArray_NDIM(array) >= 1 &&
                            PyArray_DIMS(array)[PyArray_NDIM(array) - 1] == components &&
                            PyArray_ISNOTSWAPPED(array) && PyArray_ISALIGNED(array);
        const Memory memory = shaped ? memory_of(array) : Memory::foreign;
        if (memory == Memory::foreign || (PyArray_NDIM(array) == 1 && memory != Memory::immutable)) {
            PyErr_Format(PyExc_TypeError,
                         "%s must be a native float32 or float64 array of shape (..., %d), read-only, over "
                         "memory no one else can write: an array it owns through read-only views, or for a "
                         "single item an immutable bytes object",
                         static_cast<const char*>(name), int(components));
            return -1;
        }
        if (PyArray_NDIM(array) == 1) {
            const char* data = PyArray_BYTES(array);
            const npy_intp* strides = PyArray_STRIDES(array);
            if (type == NPY_DOUBLE)
                self->value.d = Layout<Item<double>>::template load<false>(data, strides, 0);
            else
                self->value.f = Layout<Item<float>>::template load<false>(data, strides, 0);
            self->type = type;
        }
        self->array = Py_NewRef(value);
        return 0;
    }

    static void dealloc(PyObject* o)
    {
        auto* self = reinterpret_cast<ValueObject*>(o);
        Py_CLEAR(self->array);
        Py_TYPE(o)->tp_free(o);
    }

    // A base class only: its operators call methods that the Python subclass defines.
    static PyObject* new_object(PyTypeObject* cls, PyObject*, PyObject*)
    {
        if (cls->tp_base == &PyBaseObject_Type) {
            PyErr_Format(PyExc_TypeError, "%s is not instantiable; use its Python subclass", cls->tp_name);
            return nullptr;
        }
        return cls->tp_alloc(cls, 0);
    }

    // The type object, less what each value type adds (name, doc, numbers, methods).
    static PyTypeObject base_type(const char* name, const char* doc, PyGetSetDef* getset)
    {
        PyTypeObject t{};  // the fields not set here are zero, as PyVarObject_HEAD_INIT would leave them
        Py_SET_REFCNT(reinterpret_cast<PyObject*>(&t), 1);
        t.tp_name = name;
        t.tp_basicsize = sizeof(ValueObject);
        t.tp_dealloc = dealloc;
        t.tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE;
        t.tp_doc = doc;
        t.tp_getset = getset;
        t.tp_new = new_object;
        return t;
    }
};

// ---------------------------------------------------------------- what the fast operators share

// The general-case methods of the Python subclass, by name, interned once (at import).
template <int Count> struct GeneralMethods {
    const char* const names[Count];
    PyObject* objects[Count] = {};

    int intern()
    {
        for (int m = 0; m < Count; ++m) {
            if (objects[m] == nullptr) objects[m] = PyUnicode_InternFromString(names[m]);
            if (objects[m] == nullptr) return -1;
        }
        return 0;
    }

    PyObject* call(PyObject* self, int method, PyObject* arg) const
    {
        return PyObject_CallMethodOneArg(self, objects[method], arg);
    }
};

// One vector as the object layer would convert it for a float64 item: a list
// or tuple of three Python floats or ints. (An ndarray goes through read_item.)
inline bool read_sequence(PyObject* v, Vec3<double>& out)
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

// The one vector operand of a single item of type T (Quaternion.rotate's v,
// DualQuaternion.transform's point): an ndarray of T of shape (3,), or for
// float64 also a list or tuple of three Python numbers. False for anything
// else, which the Python method then converts, checks and broadcasts.
template <class T> bool read_vector(PyObject* v, Vec3<T>& out)
{
    if (read_item(v, out)) return true;
    if constexpr (std::is_same_v<T, double>)
        return read_sequence(v, out);
    else
        return false;
}

}  // namespace qio
