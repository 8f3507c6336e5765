// The single-item fast path: one kernel call on one item, without NumPy's ufunc
// machinery, for calls whose NumPy overhead (about 0.5 us) would dwarf the math.
//
// It is an optimization only, never a second set of rules. It takes the call
// when every operand is a native-order, aligned float32 or float64 ndarray (all
// of one dtype) of exactly the core shape, or for a scalar operand a Python
// float (weak, as in NEP 50) or a NumPy float scalar of that dtype, and it gives
// the gufunc's result for those inputs. For anything else it returns None and
// the caller goes the general way. If the kernel raised an IEEE flag (invalid,
// divide by zero, overflow, underflow) the result is dropped and None returned
// too, so that the gufunc recomputes it and reports the flag as np.errstate
// says; the cost of that second computation is paid only on degenerate input.
#pragma once

#include <Python.h>
#include <numpy/arrayobject.h>
#include <numpy/arrayscalars.h>

#include <cfenv>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gufunc.hpp"

namespace qio {

constexpr int ieee_trouble = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW | FE_UNDERFLOW;

// Clears those flags before a fast call. Testing first, as NumPy does: on x86,
// clearing (which rewrites the x87 environment) costs far more than testing.
inline void clear_ieee_trouble()
{
    if (std::fetestexcept(ieee_trouble)) std::feclearexcept(ieee_trouble);
}

// A compiler barrier on `value`: the compiler must assume it is read and changed
// here. To the optimizer floating-point arithmetic has no side effects, so it
// may move a kernel's arithmetic across the calls that clear and test the flags
// (NumPy guards its own flag tests the same way); escaping the inputs after the
// clear and the outputs before the test pins the arithmetic between them.
template <class V> inline void escape(V& value)
{
#if defined(__GNUC__) || defined(__clang__)
    asm volatile("" : "+m"(value));
#else
    static void (*volatile opaque)(void*) = [](void*) {};
    opaque(&value);
#endif
}

// Runs kernel(values...) between the barriers; true when it raised no IEEE
// trouble and reported no condition (kernels/common.hpp): either is the
// gufunc's to report, as np.errstate says or as a UserWarning.
template <class Kernel, class... Values> inline bool run_quietly(Kernel kernel, Values&... values)
{
    clear_ieee_trouble();
    reported_conditions = 0;
    (escape(values), ...);
    kernel(values...);
    (escape(values), ...);
    return !std::fetestexcept(ieee_trouble) && reported_conditions == 0;
}

// The core shape of each value type, for checking and allocating arrays.
template <class V> struct CoreShape {
    static constexpr int ndim = 0;
    static constexpr npy_intp dims[1] = {0};
};
template <class T> struct CoreShape<Quat<T>> {
    static constexpr int ndim = 1;
    static constexpr npy_intp dims[1] = {4};
};
template <class T> struct CoreShape<Vec3<T>> {
    static constexpr int ndim = 1;
    static constexpr npy_intp dims[1] = {3};
};
template <class T> struct CoreShape<DualQuat<T>> {
    static constexpr int ndim = 1;
    static constexpr npy_intp dims[1] = {8};
};
template <class T> struct CoreShape<Twist<T>> {
    static constexpr int ndim = 1;
    static constexpr npy_intp dims[1] = {6};
};
template <class T> struct CoreShape<Mat3<T>> {
    static constexpr int ndim = 2;
    static constexpr npy_intp dims[2] = {3, 3};
};
template <class T> struct CoreShape<Mat4<T>> {
    static constexpr int ndim = 2;
    static constexpr npy_intp dims[2] = {4, 4};
};

// The NumPy type number of an ndarray the fast path may read, or -1.
inline int array_type_of(PyObject* value)
{
    if (!PyArray_CheckExact(value)) return -1;
    auto* array = reinterpret_cast<PyArrayObject*>(value);
    const int type = PyArray_TYPE(array);
    if ((type != NPY_DOUBLE && type != NPY_FLOAT) || !PyArray_ISNOTSWAPPED(array) || !PyArray_ISALIGNED(array))
        return -1;
    return type;
}

// The same for an ndarray or a NumPy float scalar (typed as strongly as an
// array): the dtype an operand imposes on the call. A scalar is only ever
// read as a scalar (read_item), never as an array.
inline int fast_type_of(PyObject* value)
{
    if (PyArray_IsScalar(value, Double)) return NPY_DOUBLE;
    if (PyArray_IsScalar(value, Float)) return NPY_FLOAT;
    return array_type_of(value);
}

// Reads one item of value type V from `value`: an ndarray of type T with exactly
// V's core shape (any strides), or for a scalar a Python float or a NumPy scalar
// of type T. False for anything else.
template <class V> bool read_item(PyObject* value, V& item)
{
    using T = typename Layout<V>::Scalar;
    using Shape = CoreShape<V>;
    if constexpr (Shape::ndim == 0) {
        if (PyFloat_CheckExact(value)) {
            const double x = PyFloat_AS_DOUBLE(value);
            item = static_cast<T>(x);  // weak: takes the arrays' type
            // A cast that overflows or underflows is NumPy's to report ("in cast"),
            // and the flag would be cleared before the kernel runs: decline.
            const double back = double(item);
            return !(std::isgreater(std::fabs(x), double(std::numeric_limits<T>::max())) ||
                     (x != 0 && std::isless(std::fabs(back), double(std::numeric_limits<T>::min()))));
        }
        if constexpr (std::is_same_v<T, double>) {
            if (PyArray_IsScalar(value, Double)) {
                item = PyArrayScalar_VAL(value, Double);
                return true;
            }
        } else {
            if (PyArray_IsScalar(value, Float)) {
                item = PyArrayScalar_VAL(value, Float);
                return true;
            }
        }
    }
    if (array_type_of(value) != npy_type_of<T>()) return false;
    auto* array = reinterpret_cast<PyArrayObject*>(value);
    if (PyArray_NDIM(array) != Shape::ndim) return false;
    for (int d = 0; d < Shape::ndim; ++d)
        if (PyArray_DIMS(array)[d] != Shape::dims[d]) return false;
    item = Layout<V>::template load<false>(PyArray_BYTES(array), PyArray_STRIDES(array), 0);
    return true;
}

// A new ndarray holding `item` (a NumPy scalar for a 0-d result, as ufuncs return).
template <class V> PyObject* new_result(const V& item)
{
    using T = typename Layout<V>::Scalar;
    using Shape = CoreShape<V>;
    if constexpr (Shape::ndim == 0) {
        PyArray_Descr* descr = PyArray_DescrFromType(npy_type_of<T>());
        PyObject* scalar = PyArray_Scalar(const_cast<V*>(&item), descr, nullptr);
        Py_DECREF(descr);
        return scalar;
    } else {
        PyObject* result = PyArray_SimpleNew(Shape::ndim, const_cast<npy_intp*>(Shape::dims), npy_type_of<T>());
        if (result == nullptr) return nullptr;
        auto* array = reinterpret_cast<PyArrayObject*>(result);
        Layout<V>::template store<true>(PyArray_BYTES(array), nullptr, item);
        return result;
    }
}

template <auto Kernel> struct Single;

template <class... Params, void (*Kernel)(Params...)> struct Single<Kernel> {
    using G = Gufunc<Kernel>;
    using Args = typename G::Args;
    template <std::size_t I> using Arg = std::tuple_element_t<I, Args>;
    using Indices = typename G::Indices;
    static constexpr int nout = G::nout;

    // Only fixed shapes of float operands: anything else goes to the gufunc.
    template <std::size_t... I> static constexpr bool supported(std::index_sequence<I...>)
    {
        return G::fixed && (std::is_floating_point_v<typename Layout<Value<Arg<I>>>::Scalar> && ...);
    }

    // values: the input operands in order (nin of them). A new reference, None
    // for "not taken here", or nullptr with a Python error (allocation failed).
    static PyObject* call(PyObject* const* values, const LoopData* data)
    {
        if constexpr (supported(Indices{}))
            return call_indexed(values, data, Indices{});
        else
            Py_RETURN_NONE;
    }

  private:
    template <std::size_t... I>
    static PyObject* call_indexed(PyObject* const* values, const LoopData* data, std::index_sequence<I...>)
    {
        std::tuple<Value<Arg<I>>...> items{};
        // Inputs come first in a kernel's operand list, so input I is values[I].
        if (!(read_input<Arg<I>>(values, I, std::get<I>(items)) && ...)) Py_RETURN_NONE;
        bool quiet;
        if constexpr (G::has_parameters) {
            const auto& parameters = *static_cast<const typename G::ParameterType*>(data->parameters);
            quiet = run_quietly([&parameters](Value<Arg<I>>&... v) { Kernel(parameters, v...); },
                                std::get<I>(items)...);
        } else {
            quiet = run_quietly(Kernel, std::get<I>(items)...);
        }
        if (!quiet) Py_RETURN_NONE;  // the gufunc reports it
        PyObject* results[nout] = {};
        int k = 0;
        (collect<Arg<I>>(std::get<I>(items), results, k), ...);
        for (PyObject* r : results) {
            if (r == nullptr) {  // out of memory: give back what was made
                for (PyObject* made : results) Py_XDECREF(made);
                return nullptr;
            }
        }
        if constexpr (nout == 1) {
            return results[0];
        } else {
            PyObject* tuple = PyTuple_New(nout);
            for (int i = 0; i < nout; ++i) {
                if (tuple != nullptr)
                    PyTuple_SET_ITEM(tuple, i, results[i]);  // steals the reference
                else
                    Py_DECREF(results[i]);
            }
            return tuple;
        }
    }

    template <class P> static bool read_input(PyObject* const* values, std::size_t i, Value<P>& item)
    {
        if constexpr (is_output<P>)
            return true;
        else
            return read_item(values[i], item);
    }

    template <class P> static void collect(const Value<P>& item, PyObject** results, int& k)
    {
        if constexpr (is_output<P>) {
            const bool failed_before = k > 0 && results[k - 1] == nullptr;  // stop allocating
            results[k] = failed_before ? nullptr : new_result(item);
            ++k;
        }
    }
};

// The METH_O entry point for the Python layer: `operands` is the tuple of the
// call's (name, value) pairs, as quaternio._validation.call receives them (so
// it passes them on without building a new tuple), `self` a capsule holding
// the gufunc's LoopData (for kernels with Parameters). float32 and float64
// inputs are dispatched to the kernel of their type.
template <auto KernelFloat, auto KernelDouble> PyObject* single_entry(PyObject* self, PyObject* operands)
{
    constexpr std::size_t nin = std::size_t(Gufunc<KernelDouble>::nin);
    if (!PyTuple_CheckExact(operands) || PyTuple_GET_SIZE(operands) != Py_ssize_t(nin)) Py_RETURN_NONE;
    PyObject* values[nin];
    int type = -1;
    for (std::size_t i = 0; i < nin; ++i) {
        PyObject* operand = PyTuple_GET_ITEM(operands, i);
        if (!PyTuple_CheckExact(operand) || PyTuple_GET_SIZE(operand) != 2) Py_RETURN_NONE;
        values[i] = PyTuple_GET_ITEM(operand, 1);
        const int t = fast_type_of(values[i]);
        if (t != -1) {
            if (type != -1 && t != type) Py_RETURN_NONE;  // mixed dtypes: NumPy's promotion decides
            type = t;
        }
    }
    const auto* data = static_cast<const LoopData*>(PyCapsule_GetPointer(self, nullptr));
    if (data == nullptr) return nullptr;
    if (type == NPY_FLOAT) return Single<KernelFloat>::call(values, data);
    if (type == NPY_DOUBLE) return Single<KernelDouble>::call(values, data);
    Py_RETURN_NONE;
}

}  // namespace qio
