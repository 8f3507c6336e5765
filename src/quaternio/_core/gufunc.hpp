// From a scalar kernel to a NumPy gufunc inner loop.
//
// A kernel `void k(const A& a, const B& b, C& c)` (inputs by const reference,
// outputs by reference, see kernels.hpp) becomes the loop Gufunc<&k<T>>::loop:
// for each of the n items of the outer loop it reads every input operand from
// strided memory into a value, calls the kernel, and writes the outputs back.
// Layout<V> says how a value of type V sits in its operand's core dimensions.
//
// Three variants of the same loop are compiled, chosen per call:
//   * packed core and packed outer strides (plain C-contiguous batches): constant
//     strides throughout, which the compiler can unroll and vectorize;
//   * packed core, any outer stride (e.g. every other quaternion of a batch);
//   * anything else (transposed views, negative or zero strides).
// NumPy has already checked the core dimensions against the signature, so the
// loop never sees a wrong shape; it only walks memory. NumPy also guarantees
// aligned data for loops like these (it buffers unaligned input).
#pragma once

#include <Python.h>
#include <numpy/ndarraytypes.h>

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "kernels.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define QIO_INLINE_ALL __attribute__((flatten))
#else
#define QIO_INLINE_ALL
#endif

namespace qio {

// The same type as NumPy's PyUFuncGenericFunction; module.cpp checks that.
using LoopFunction = void (*)(char** args, npy_intp const* dimensions, npy_intp const* steps, void* data);

template <class T> inline T read(const char* p, npy_intp offset)
{
    return *reinterpret_cast<const T*>(p + offset);
}
template <class T> inline void write(char* p, npy_intp offset, T value)
{
    *reinterpret_cast<T*>(p + offset) = value;
}

// Layout<V>: ncore core dimensions; packed(core) tells whether the core strides
// are the C-contiguous ones; load/store take the core strides (ignored when
// Packed, so the compiler sees constants).
template <class V> struct Layout {  // a scalar: no core dimension
    static_assert(std::is_floating_point_v<V>, "kernel operands are float, double or qio:: types");
    using Scalar = V;
    static constexpr int ncore = 0;
    static constexpr npy_intp size = sizeof(V);
    static bool packed(const npy_intp*) { return true; }
    template <bool Packed> static V load(const char* p, const npy_intp*) { return read<V>(p, 0); }
    template <bool Packed> static void store(char* p, const npy_intp*, const V& v) { write<V>(p, 0, v); }
};

// One core dimension of N elements: Quat (N = 4) and Vec3 (N = 3).
template <class T, int N> struct VectorLayout {
    using Scalar = T;
    static constexpr int ncore = 1;
    static constexpr npy_intp size = N * sizeof(T);
    static bool packed(const npy_intp* core) { return core[0] == npy_intp(sizeof(T)); }
    template <bool Packed> static npy_intp stride(const npy_intp* core)
    {
        return Packed ? npy_intp(sizeof(T)) : core[0];
    }
};

template <class T> struct Layout<Quat<T>> : VectorLayout<T, 4> {
    template <bool Packed> static Quat<T> load(const char* p, const npy_intp* core)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        return {read<T>(p, 0), read<T>(p, s), read<T>(p, 2 * s), read<T>(p, 3 * s)};
    }
    template <bool Packed> static void store(char* p, const npy_intp* core, const Quat<T>& q)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        write(p, 0, q.w), write(p, s, q.x), write(p, 2 * s, q.y), write(p, 3 * s, q.z);
    }
};

template <class T> struct Layout<Vec3<T>> : VectorLayout<T, 3> {
    template <bool Packed> static Vec3<T> load(const char* p, const npy_intp* core)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        return {read<T>(p, 0), read<T>(p, s), read<T>(p, 2 * s)};
    }
    template <bool Packed> static void store(char* p, const npy_intp* core, const Vec3<T>& v)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        write(p, 0, v.x), write(p, s, v.y), write(p, 2 * s, v.z);
    }
};

// Two core dimensions (rows, columns) of an N x N matrix: Mat3 and Mat4.
template <class T, int N, class M> struct MatrixLayout {
    using Scalar = T;
    static constexpr int ncore = 2;
    static constexpr npy_intp size = N * N * sizeof(T);
    static bool packed(const npy_intp* core)
    {
        return core[0] == npy_intp(N * sizeof(T)) && core[1] == npy_intp(sizeof(T));
    }
    template <bool Packed> static M load(const char* p, const npy_intp* core)
    {
        const npy_intp rs = Packed ? npy_intp(N * sizeof(T)) : core[0];
        const npy_intp cs = Packed ? npy_intp(sizeof(T)) : core[1];
        M a;
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) a.m[i][j] = read<T>(p, i * rs + j * cs);
        return a;
    }
    template <bool Packed> static void store(char* p, const npy_intp* core, const M& a)
    {
        const npy_intp rs = Packed ? npy_intp(N * sizeof(T)) : core[0];
        const npy_intp cs = Packed ? npy_intp(sizeof(T)) : core[1];
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) write(p, i * rs + j * cs, a.m[i][j]);
    }
};

template <class T> struct Layout<Mat3<T>> : MatrixLayout<T, 3, Mat3<T>> {};
template <class T> struct Layout<Mat4<T>> : MatrixLayout<T, 4, Mat4<T>> {};

template <class T> constexpr char npy_type_of();
template <> constexpr char npy_type_of<float>() { return NPY_FLOAT; }
template <> constexpr char npy_type_of<double>() { return NPY_DOUBLE; }

template <auto Kernel> struct Gufunc;

template <class... Params, void (*Kernel)(Params...)> struct Gufunc<Kernel> {
    template <class P> using Value = std::remove_cv_t<std::remove_reference_t<P>>;
    template <class P> static constexpr bool is_output = !std::is_const_v<std::remove_reference_t<P>>;

    static constexpr int nargs = int(sizeof...(Params));
    static constexpr int nout = (int(is_output<Params>) + ...);
    static constexpr int nin = nargs - nout;
    using Scalar = typename Layout<Value<std::tuple_element_t<0, std::tuple<Params...>>>>::Scalar;
    static_assert((std::is_same_v<typename Layout<Value<Params>>::Scalar, Scalar> && ...),
                  "all operands of a kernel share one floating-point type");
    static_assert((std::is_reference_v<Params> && ...), "kernel parameters are references");

    // Where operand i's core strides start within steps[nargs:].
    static constexpr int core_offset(int i)
    {
        constexpr int ncore[] = {Layout<Value<Params>>::ncore...};
        int offset = 0;
        for (int j = 0; j < i; ++j) offset += ncore[j];
        return offset;
    }

    static void loop(char** args, npy_intp const* dimensions, npy_intp const* steps, void*)
    {
        const npy_intp* core = steps + nargs;
        const npy_intp n = dimensions[0];
        if (packed_core(core, std::index_sequence_for<Params...>{})) {
            if (packed_outer(steps, std::index_sequence_for<Params...>{}))
                run<true, true>(args, n, steps, core);
            else if (!run_with_one_fixed(args, n, steps, core, std::make_index_sequence<nin>{}))
                run<true, false>(args, n, steps, core);
        } else {
            run<false, false>(args, n, steps, core);
        }
    }

  private:
    template <std::size_t... I> static bool packed_core(const npy_intp* core, std::index_sequence<I...>)
    {
        return (Layout<Value<Params>>::packed(core + core_offset(I)) && ...);
    }
    template <std::size_t... I> static bool packed_outer(const npy_intp* steps, std::index_sequence<I...>)
    {
        return ((steps[I] == Layout<Value<Params>>::size) && ...);
    }

    // One input broadcast over the others (stride 0: one quaternion rotating N
    // vectors, one translation for N transforms), everything else packed: that
    // input is read once, so the compiler can also compute what the kernel
    // derives from it alone (the normalized quaternion, say) once, outside the
    // loop. Returns false if no input is like that.
    template <std::size_t... F>
    static bool run_with_one_fixed(char** args, npy_intp n, const npy_intp* steps, const npy_intp* core,
                                   std::index_sequence<F...>)
    {
        return ((is_only_fixed<int(F)>(steps) && (run<true, true, int(F)>(args, n, steps, core), true)) || ...);
    }
    template <int Fixed> static bool is_only_fixed(const npy_intp* steps)
    {
        constexpr npy_intp size[] = {Layout<Value<Params>>::size...};
        for (int i = 0; i < nargs; ++i)
            if (steps[i] != (i == Fixed ? 0 : size[i])) return false;
        return true;
    }

    template <bool PackedCore, bool PackedOuter, int Fixed = -1>
    static void run(char** args, npy_intp n, const npy_intp* steps, const npy_intp* core)
    {
        run_indexed<PackedCore, PackedOuter, Fixed>(args, n, steps, core, std::index_sequence_for<Params...>{});
    }

    // QIO_INLINE_ALL: the whole kernel is inlined into the loop, so that its
    // arithmetic is scheduled across items (compilers give up inlining the
    // larger kernels, slerp and from_matrix, on their own).
    template <bool PackedCore, bool PackedOuter, int Fixed, std::size_t... I>
    QIO_INLINE_ALL static void run_indexed(char** args, npy_intp n, const npy_intp* steps, const npy_intp* core,
                                           std::index_sequence<I...>)
    {
        if (n <= 0) return;
        char* ptr[] = {args[I]...};
        const npy_intp step[] = {(int(I) == Fixed ? 0 : PackedOuter ? Layout<Value<Params>>::size : steps[I])...};
        // NumPy copies inputs that overlap an output, so a fixed input cannot
        // change while the loop writes.
        const std::tuple<Value<Params>...> first{load<PackedCore, Params>(ptr[I], core + core_offset(I))...};
        for (npy_intp item = 0; item < n; ++item) {
            std::tuple<Value<Params>...> values{
                (int(I) == Fixed ? std::get<I>(first)
                                 : load<PackedCore, Params>(ptr[I], core + core_offset(I)))...};
            Kernel(std::get<I>(values)...);
            (store<PackedCore, Params>(ptr[I], core + core_offset(I), std::get<I>(values)), ...);
            ((ptr[I] += step[I]), ...);
        }
    }

    template <bool PackedCore, class P> static Value<P> load(const char* p, const npy_intp* core)
    {
        if constexpr (is_output<P>)
            return Value<P>{};  // outputs are only written
        else
            return Layout<Value<P>>::template load<PackedCore>(p, core);
    }
    template <bool PackedCore, class P> static void store(char* p, const npy_intp* core, const Value<P>& v)
    {
        if constexpr (is_output<P>) Layout<Value<P>>::template store<PackedCore>(p, core, v);
    }
};

}  // namespace qio
