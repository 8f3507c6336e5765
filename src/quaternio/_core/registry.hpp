// The registration tables: one row per gufunc, filled by the family files
// (algebra.cpp, rotation.cpp, conversions.cpp, euler.cpp, interpolation.cpp,
// kinematics.cpp, keyframes.cpp, estimation.cpp, symmetry.cpp, testing.cpp) and read by
// module.cpp. A row names a kernel template and gives a docstring; its
// signature, operand types and loops are derived from the kernel.
#pragma once

#include <Python.h>

#include <cstddef>
#include <type_traits>

#include "gufunc.hpp"
#include "single.hpp"

namespace qio {

// One row: a gufunc's name and docstring, what is derived from its kernel (the
// signature, the float32 and float64 loops with each operand's NumPy type, the
// single-item fast path), and the loop data NumPy passes to both loops.
struct GufuncSpec {
    const char* name;
    const char* doc;
    const char* (*signature)();
    int nin;
    int nout;
    LoopFunction loops[2];
    char types[2 * max_args];
    LoopData data;         // dim_index filled in by module.cpp from the parsed signature
    void* loop_data[2];    // both &data (set by module.cpp: the row's address is final there)
    PyMethodDef single;    // METH_O: single_entry, see single.hpp
};

// The row of a kernel; `parameters` is given exactly when its first parameter
// is a Parameters type, and must be of that type (checked at compile time).
template <auto KernelFloat, auto KernelDouble, auto LanesFloat = nullptr, auto LanesDouble = nullptr>
constexpr GufuncSpec make_row(const char* name, const char* doc, const void* parameters)
{
    using F = Gufunc<KernelFloat, LanesFloat>;
    using D = Gufunc<KernelDouble, LanesDouble>;
    static_assert(F::nin == D::nin && F::nout == D::nout, "one kernel, two dtypes");
    static_assert(std::is_same_v<typename F::Scalar, float> && std::is_same_v<typename D::Scalar, double>);
    static_assert(std::is_same_v<typename F::ParameterType, typename D::ParameterType>);
    GufuncSpec spec{name,
                    doc,
                    &D::signature,
                    F::nin,
                    F::nout,
                    {&F::loop, &D::loop},
                    {},
                    {parameters, {}},
                    {nullptr, nullptr},
                    {name, &single_entry<KernelFloat, KernelDouble>, METH_O, nullptr}};
    for (int i = 0; i < F::nargs; ++i) {
        spec.types[i] = F::npy_type(i);
        spec.types[F::nargs + i] = D::npy_type(i);
    }
    return spec;
}

template <auto KernelFloat, auto KernelDouble, auto LanesFloat = nullptr, auto LanesDouble = nullptr>
constexpr GufuncSpec make_spec(const char* name, const char* doc)
{
    static_assert(!Gufunc<KernelDouble>::has_parameters, "this kernel takes Parameters: use QIO_GUFUNC_WITH");
    return make_row<KernelFloat, KernelDouble, LanesFloat, LanesDouble>(name, doc, nullptr);
}

template <auto KernelFloat, auto KernelDouble>
constexpr GufuncSpec make_spec(const char* name, const char* doc,
                               const typename Gufunc<KernelDouble>::ParameterType* parameters)
{
    static_assert(Gufunc<KernelDouble>::has_parameters, "this kernel takes no Parameters: use QIO_GUFUNC");
    return make_row<KernelFloat, KernelDouble>(name, doc, parameters);
}

// A table row for kernel template K, instantiated for float and double, named K.
#define QIO_GUFUNC(K, doc) ::qio::make_spec<&::qio::K<float>, &::qio::K<double>>(#K, doc)
// The same for a kernel written in the lane model whose helpers all have lane
// versions (kernels/lanes.hpp): also instantiated for lanes of float and of
// double, which the loops over packed items run on blocks in the safe range.
#if QIO_HAS_LANES
#define QIO_LANES_OF(K, T) &::qio::K<::qio::Lanes<T, ::qio::lane_width<T>>>
#else
#define QIO_LANES_OF(K, T) nullptr
#endif
#define QIO_GUFUNC_LANES(K, doc)                                                                             \
    ::qio::make_spec<&::qio::K<float>, &::qio::K<double>, QIO_LANES_OF(K, float), QIO_LANES_OF(K, double)>( \
        #K, doc)
// A row named `name` for kernel template K with the per-gufunc Parameters `parameters`.
// A kernel of a namespace inside qio, registered as space_K: qio::dual::mul as dual_mul.
#define QIO_GUFUNC_OF(space, K, doc) \
    ::qio::make_spec<&::qio::space::K<float>, &::qio::space::K<double>>(#space "_" #K, doc)
#define QIO_GUFUNC_WITH(name, K, parameters, doc) \
    ::qio::make_spec<&::qio::K<float>, &::qio::K<double>>(name, doc, &(parameters))

struct GufuncTable {
    const char* module;  // "": the extension module itself; else the name of a submodule
    GufuncSpec* rows;    // not const: NumPy keeps pointers into the rows
    std::size_t count;
};

extern const GufuncTable algebra_gufuncs;
extern const GufuncTable rotation_gufuncs;
extern const GufuncTable conversion_gufuncs;
extern const GufuncTable euler_gufuncs;
extern const GufuncTable interpolation_gufuncs;
extern const GufuncTable kinematics_gufuncs;
extern const GufuncTable keyframes_gufuncs;
extern const GufuncTable estimation_gufuncs;
extern const GufuncTable symmetry_gufuncs;
extern const GufuncTable dual_gufuncs;
extern const GufuncTable testing_gufuncs;

}  // namespace qio
