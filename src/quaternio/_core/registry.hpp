// The registration tables: one row per gufunc, filled by the family files
// (algebra.cpp, rotation.cpp, conversions.cpp) and read by module.cpp.
#pragma once

#include <Python.h>

#include <cstddef>
#include <type_traits>

#include "gufunc.hpp"
#include "single.hpp"

namespace qio {

// One row: a gufunc's name, signature, docstring, its float32 and float64 loops
// (all operands of one dtype per loop), and its single-item fast path.
constexpr int max_args = 4;
struct GufuncSpec {
    const char* name;
    const char* signature;
    const char* doc;
    int nin;
    int nout;
    LoopFunction loops[2];
    char types[2 * max_args];
    PyMethodDef single;  // METH_O: single_entry, see single.hpp
};

template <auto KernelFloat, auto KernelDouble>
constexpr GufuncSpec make_spec(const char* name, const char* signature, const char* doc)
{
    using F = Gufunc<KernelFloat>;
    using D = Gufunc<KernelDouble>;
    static_assert(F::nin == D::nin && F::nout == D::nout, "one kernel, two dtypes");
    static_assert(std::is_same_v<typename F::Scalar, float> && std::is_same_v<typename D::Scalar, double>);
    static_assert(F::nargs <= max_args, "raise max_args");
    GufuncSpec spec{name,
                    signature,
                    doc,
                    F::nin,
                    F::nout,
                    {&F::loop, &D::loop},
                    {},
                    {name, &single_entry<KernelFloat, KernelDouble>, METH_O, nullptr}};
    for (int i = 0; i < F::nargs; ++i) {
        spec.types[i] = npy_type_of<float>();
        spec.types[F::nargs + i] = npy_type_of<double>();
    }
    return spec;
}

// A table row for kernel template K, instantiated for float and double.
#define QIO_GUFUNC(K, signature, doc) ::qio::make_spec<&::qio::K<float>, &::qio::K<double>>(#K, signature, doc)

struct GufuncTable {
    GufuncSpec* rows;  // not const: NumPy keeps pointers into the rows
    std::size_t count;
};

extern const GufuncTable algebra_gufuncs;
extern const GufuncTable rotation_gufuncs;
extern const GufuncTable conversion_gufuncs;

}  // namespace qio
