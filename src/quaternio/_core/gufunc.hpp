// From a scalar kernel to a NumPy gufunc inner loop and its signature.
//
// A kernel `void k(const A& a, const B& b, C& c)` (inputs by const reference,
// outputs by reference, see kernels/common.hpp) becomes the loop
// Gufunc<&k<T>>::loop: for each of the n items of the outer loop it reads every
// input operand from strided memory into a value, calls the kernel, and writes
// the outputs back. Layout<V> says how a value of type V sits in its operand's
// core dimensions, and gives the text of those dimensions, so the gufunc
// signature ("(4),(3)->(3)") is derived from the kernel's parameter types
// (Gufunc<K>::signature) and never typed by hand.
//
// What a kernel's parameter list may hold:
//   * float or double (a core shape of ()), Vec3<T> (3), Quat<T> (4),
//     Mat3<T> (3,3), Mat4<T> (4,4): one floating-point type T per kernel;
//   * bool and std::int64_t operands (masks, counts, indices) beside them;
//   * Rows<V, 'n'>: a variable-length core dimension named n of V values
//     ("(n,4)" for Rows<Quat<T>>), read through the view, or written through it
//     for an output; operands that share the name share the length;
//   * first, optionally, `const P&` with P derived from Parameters: data fixed
//     per gufunc (the axes of an Euler sequence, say), passed through NumPy's
//     loop data, so that one kernel serves many gufuncs.
//
// Four variants of the same loop are compiled, chosen per call:
//   * packed core and packed outer strides (plain C-contiguous batches): constant
//     strides throughout, which the compiler can unroll and vectorize;
//   * the same but for one input broadcast over the rest (stride 0), read once;
//   * packed core, any outer stride (e.g. every other quaternion of a batch);
//   * anything else (transposed views, negative or zero strides), and every
//     kernel with a Rows operand.
// NumPy has already checked the core dimensions against the signature, so the
// loop never sees a wrong shape; it only walks memory. NumPy also guarantees
// aligned data for loops like these (it buffers unaligned input).
#pragma once

#include <Python.h>
#include <numpy/ndarraytypes.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "kernels/common.hpp"
#include "kernels/lanes.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define QIO_INLINE_ALL __attribute__((flatten))
#define QIO_NOINLINE __attribute__((noinline))
#else
#define QIO_INLINE_ALL
#define QIO_NOINLINE
#endif

namespace qio {

// The same type as NumPy's PyUFuncGenericFunction; module.cpp checks that.
using LoopFunction = void (*)(char** args, npy_intp const* dimensions, npy_intp const* steps, void* data);

// Per-gufunc constants a kernel may take as its first parameter: Parameters, in kernels/common.hpp.

constexpr int max_args = 6;

// What NumPy's loop data pointer points to, one per gufunc (registry.hpp).
struct LoopData {
    const void* parameters;     // the kernel's Parameters, or nullptr
    int dim_index[max_args];    // per operand: its first core dimension in dimensions[1:]
};

// Rows<V, Name>, a variable-length core dimension named Name of V values (a
// view into the operand's memory for one item of the outer loop), is declared
// in kernels/common.hpp, where kernels that take one find it; defined below.

template <class T> inline T read(const char* p, npy_intp offset)
{
    return *reinterpret_cast<const T*>(p + offset);
}
template <class T> inline void write(char* p, npy_intp offset, T value)
{
    *reinterpret_cast<T*>(p + offset) = value;
}

template <class T> constexpr char npy_type_of();
template <> constexpr char npy_type_of<float>() { return NPY_FLOAT; }
template <> constexpr char npy_type_of<double>() { return NPY_DOUBLE; }
template <> constexpr char npy_type_of<bool>() { return NPY_BOOL; }
template <> constexpr char npy_type_of<std::int64_t>() { return NPY_INT64; }

// Layout<V>: ncore core dimensions and their text in a signature; `fixed` when
// the core shape is known at compile time (then `size` is its packed byte size
// and packed(core) tells whether the core strides are the C-contiguous ones);
// load/store take the core strides (ignored when Packed, so the compiler sees
// constants) and, for a Rows operand, the length of its named dimension.
// Scalar is the floating-point type of the operand, or void for bool and int.
template <class V> struct Layout {  // a scalar: no core dimension
    static_assert(std::is_arithmetic_v<V>, "kernel operands are float, double, bool, int64 or qio:: types");
    using Scalar = std::conditional_t<std::is_floating_point_v<V>, V, void>;
    static constexpr int ncore = 0;
    static constexpr bool fixed = true;
    static constexpr bool is_view = false;
    static constexpr npy_intp size = sizeof(V);
    static constexpr char npy_type = npy_type_of<V>();
    static std::string text() { return ""; }
    static bool packed(const npy_intp*) { return true; }
    template <bool Packed> static V load(const char* p, const npy_intp*, npy_intp) { return read<V>(p, 0); }
    template <bool Packed> static void store(char* p, const npy_intp*, const V& v) { write<V>(p, 0, v); }
};

// One core dimension of N elements: Quat (N = 4) and Vec3 (N = 3).
template <class T, int N> struct VectorLayout {
    using Scalar = T;
    static constexpr int ncore = 1;
    static constexpr bool fixed = true;
    static constexpr bool is_view = false;
    static constexpr npy_intp size = N * sizeof(T);
    static constexpr char npy_type = npy_type_of<T>();
    static std::string text() { return std::to_string(N); }
    static bool packed(const npy_intp* core) { return core[0] == npy_intp(sizeof(T)); }
    template <bool Packed> static npy_intp stride(const npy_intp* core)
    {
        return Packed ? npy_intp(sizeof(T)) : core[0];
    }
};

// NumPy's bool is a byte that may hold any value (a view of uint8 data, say);
// C++'s bool must be 0 or 1, so it is read as a byte and compared.
template <> struct Layout<bool> {
    using Scalar = void;
    static constexpr int ncore = 0;
    static constexpr bool fixed = true;
    static constexpr bool is_view = false;
    static constexpr npy_intp size = sizeof(npy_bool);
    static constexpr char npy_type = NPY_BOOL;
    static std::string text() { return ""; }
    static bool packed(const npy_intp*) { return true; }
    template <bool Packed> static bool load(const char* p, const npy_intp*, npy_intp)
    {
        return read<npy_bool>(p, 0) != 0;
    }
    template <bool Packed> static void store(char* p, const npy_intp*, bool v) { write<npy_bool>(p, 0, v); }
};

template <class T> struct Layout<Quat<T>> : VectorLayout<T, 4> {
    template <bool Packed> static Quat<T> load(const char* p, const npy_intp* core, npy_intp = 0)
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
    template <bool Packed> static Vec3<T> load(const char* p, const npy_intp* core, npy_intp = 0)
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

// A dual quaternion as one core dimension of 8: the real part (w, x, y, z), then the dual part.
template <class T> struct Layout<DualQuat<T>> : VectorLayout<T, 8> {
    template <bool Packed> static DualQuat<T> load(const char* p, const npy_intp* core, npy_intp = 0)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        return {{read<T>(p, 0), read<T>(p, s), read<T>(p, 2 * s), read<T>(p, 3 * s)},
                {read<T>(p, 4 * s), read<T>(p, 5 * s), read<T>(p, 6 * s), read<T>(p, 7 * s)}};
    }
    template <bool Packed> static void store(char* p, const npy_intp* core, const DualQuat<T>& q)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        write(p, 0, q.real.w), write(p, s, q.real.x), write(p, 2 * s, q.real.y), write(p, 3 * s, q.real.z);
        write(p, 4 * s, q.dual.w), write(p, 5 * s, q.dual.x), write(p, 6 * s, q.dual.y), write(p, 7 * s, q.dual.z);
    }
};

// Exponential coordinates as one core dimension of 6: the rotation vector, then rho.
template <class T> struct Layout<Twist<T>> : VectorLayout<T, 6> {
    template <bool Packed> static Twist<T> load(const char* p, const npy_intp* core, npy_intp = 0)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        return {{read<T>(p, 0), read<T>(p, s), read<T>(p, 2 * s)}, {read<T>(p, 3 * s), read<T>(p, 4 * s), read<T>(p, 5 * s)}};
    }
    template <bool Packed> static void store(char* p, const npy_intp* core, const Twist<T>& v)
    {
        const npy_intp s = Layout::template stride<Packed>(core);
        write(p, 0, v.rotvec.x), write(p, s, v.rotvec.y), write(p, 2 * s, v.rotvec.z);
        write(p, 3 * s, v.rho.x), write(p, 4 * s, v.rho.y), write(p, 5 * s, v.rho.z);
    }
};

// Two core dimensions (rows, columns) of an N x N matrix: Mat3 and Mat4.
template <class T, int N, class M> struct MatrixLayout {
    using Scalar = T;
    static constexpr int ncore = 2;
    static constexpr bool fixed = true;
    static constexpr bool is_view = false;
    static constexpr npy_intp size = N * N * sizeof(T);
    static constexpr char npy_type = npy_type_of<T>();
    static std::string text() { return std::to_string(N) + "," + std::to_string(N); }
    static bool packed(const npy_intp* core)
    {
        return core[0] == npy_intp(N * sizeof(T)) && core[1] == npy_intp(sizeof(T));
    }
    template <bool Packed> static M load(const char* p, const npy_intp* core, npy_intp = 0)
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

template <class V, char Name> class Rows {
  public:
    Rows() = default;
    Rows(char* data, npy_intp count, npy_intp stride, const npy_intp* item_core)
        : data_(data), count_(count), stride_(stride), item_core_(item_core)
    {
    }
    npy_intp size() const { return count_; }
    V operator[](npy_intp i) const { return Layout<V>::template load<false>(data_ + i * stride_, item_core_, 0); }
    // Only through a non-const view: the kernel's outputs.
    void set(npy_intp i, const V& v) { Layout<V>::template store<false>(data_ + i * stride_, item_core_, v); }

  private:
    char* data_ = nullptr;
    npy_intp count_ = 0;
    npy_intp stride_ = 0;
    const npy_intp* item_core_ = nullptr;
};

template <class V, char Name> struct Layout<Rows<V, Name>> {
    static_assert(Layout<V>::fixed, "one variable-length dimension per operand");
    using Scalar = typename Layout<V>::Scalar;
    static constexpr int ncore = 1 + Layout<V>::ncore;
    static constexpr bool fixed = false;
    static constexpr bool is_view = true;  // loaded for outputs too, never stored
    static constexpr npy_intp size = 0;
    static constexpr char npy_type = Layout<V>::npy_type;
    static std::string text()
    {
        const std::string item = Layout<V>::text();
        return std::string(1, Name) + (item.empty() ? "" : "," + item);
    }
    static bool packed(const npy_intp*) { return false; }
    template <bool Packed> static Rows<V, Name> load(const char* p, const npy_intp* core, npy_intp count)
    {
        // A view: an output's memory is written through it.
        return {const_cast<char*>(p), count, core[0], core + 1};
    }
    template <bool Packed> static void store(char*, const npy_intp*, const Rows<V, Name>&) {}
};

// A kernel's parameter list, split into its optional Parameters and its operands.
template <class P> using Value = std::remove_cv_t<std::remove_reference_t<P>>;
template <class P> constexpr bool is_output = !std::is_const_v<std::remove_reference_t<P>>;

template <class... Ps> struct Operands {
    static constexpr bool has_parameters = false;
    using ParameterType = void;
    using Tuple = std::tuple<Ps...>;
};
template <class P0, class... Ps> struct Operands<P0, Ps...> {
    static constexpr bool has_parameters = std::is_base_of_v<Parameters, Value<P0>>;
    using ParameterType = std::conditional_t<has_parameters, Value<P0>, void>;
    using Tuple = std::conditional_t<has_parameters, std::tuple<Ps...>, std::tuple<P0, Ps...>>;
};

// The first non-void type of Ts (void if none): the kernel's floating-point type.
template <class... Ts> struct FirstFloat {
    using type = void;
};
template <class T, class... Ts> struct FirstFloat<T, Ts...> {
    using type = std::conditional_t<std::is_void_v<T>, typename FirstFloat<Ts...>::type, T>;
};

template <class Tuple> struct ScalarOf;
template <class... Ps> struct ScalarOf<std::tuple<Ps...>> {
    template <class P> using ScalarOfOne = typename Layout<Value<P>>::Scalar;
    using type = typename FirstFloat<ScalarOfOne<Ps>...>::type;
    // All floating-point operands share it (bool and int operands have none).
    static constexpr bool consistent =
        ((std::is_void_v<ScalarOfOne<Ps>> || std::is_same_v<ScalarOfOne<Ps>, type>) && ...);
};

// A kernel that first derives something from its first input alone (a matrix
// from a rotation) may say so, so that the loop derives it once where that input
// is broadcast over the others (one motion moving N points): a specialization
//   template <> struct Staged<&kernel<T>> : StagedAs<&prepare<T>, &apply<T>> {};
// beside the table row, with kernel(in0, rest...) defined as
// apply(prepare(in0), rest...), so either way gives the same bits.
template <auto Kernel> struct Staged {
    static constexpr bool defined = false;
};
template <auto Prepare, auto Apply> struct StagedAs {
    static constexpr bool defined = true;
    static constexpr auto prepare = Prepare;
    static constexpr auto apply = Apply;
};

// The lane form of a value type (lanes.hpp): Lanes<T, W> for T, Quat<Lanes<T,
// W>> for Quat<T>, and so on; in memory, each component's W lanes in a row.
template <class V, int W> struct LaneOf;
#if QIO_HAS_LANES
template <int W> struct LaneOf<float, W> {
    using type = Lanes<float, W>;
};
template <int W> struct LaneOf<double, W> {
    using type = Lanes<double, W>;
};
template <template <class> class C, class T, int W> struct LaneOf<C<T>, W> {
    using type = C<Lanes<T, W>>;
};
#endif

// The lane kernel of a table row, or nullptr where the kernel has none.
template <auto LaneKernel> constexpr bool has_lane_kernel = !std::is_same_v<decltype(LaneKernel), std::nullptr_t>;

template <auto Kernel, auto LaneKernel = nullptr> struct Gufunc;

// Kernel: the scalar kernel; LaneKernel: the same kernel compiled for lanes
// (or nullptr), which the loop over packed items runs on blocks of lane_width
// items whose inputs are all in the safe range (lanes.hpp), giving the same bits.
template <class... Params, void (*Kernel)(Params...), auto LaneKernel> struct Gufunc<Kernel, LaneKernel> {
    using Split = Operands<Params...>;
    using Args = typename Split::Tuple;  // the operands, without the Parameters
    static constexpr bool has_parameters = Split::has_parameters;
    using ParameterType = typename Split::ParameterType;

    template <std::size_t I> using Arg = std::tuple_element_t<I, Args>;
    template <std::size_t I> using ArgLayout = Layout<Value<Arg<I>>>;

    static constexpr int nargs = int(std::tuple_size_v<Args>);
    using Indices = std::make_index_sequence<std::size_t(nargs)>;

    template <std::size_t... I> static constexpr int count_outputs(std::index_sequence<I...>)
    {
        return (int(is_output<Arg<I>>) + ... + 0);
    }
    template <std::size_t... I> static constexpr bool all_fixed(std::index_sequence<I...>)
    {
        return (ArgLayout<I>::fixed && ...);
    }
    template <std::size_t... I> static constexpr bool inputs_first(std::index_sequence<I...>)
    {
        constexpr bool output[] = {is_output<Arg<I>>...};
        for (std::size_t i = 1; i < sizeof...(I); ++i)
            if (output[i - 1] && !output[i]) return false;
        return true;
    }

    static constexpr int nout = count_outputs(Indices{});
    static constexpr int nin = nargs - nout;
    static constexpr bool fixed = all_fixed(Indices{});
    using Scalar = typename ScalarOf<Args>::type;
    static_assert(std::is_floating_point_v<Scalar>, "a kernel has at least one float or double operand");
    static_assert(ScalarOf<Args>::consistent, "all floating-point operands of a kernel share one type");
    static_assert((std::is_reference_v<Params> && ...), "kernel parameters are references");
    static_assert(inputs_first(Indices{}), "a kernel's inputs come before its outputs");
    static_assert(nargs <= max_args, "raise max_args");
    static_assert(!has_lane_kernel<LaneKernel> || (fixed && !has_parameters),
                  "a lane kernel has fixed-size operands and no Parameters");

    // The gufunc signature, from the operands' layouts: "(4),(3)->(3)".
    static const char* signature()
    {
        static const std::string text = make_signature(Indices{});
        return text.c_str();
    }

    // The NumPy type of each operand in order (float or double where Scalar is).
    static constexpr char npy_type(int i) { return npy_types(Indices{})[std::size_t(i)]; }

    // Where operand i's core strides start within steps[nargs:].
    static constexpr int core_offset(int i)
    {
        const auto ncore = ncores(Indices{});
        int offset = 0;
        for (int j = 0; j < i; ++j) offset += ncore[std::size_t(j)];
        return offset;
    }

    static void loop(char** args, npy_intp const* dimensions, npy_intp const* steps, void* data)
    {
        const auto* loop_data = static_cast<const LoopData*>(data);
        const npy_intp* core = steps + nargs;
        const npy_intp n = dimensions[0];
        if constexpr (fixed) {
            if (packed_core(core, Indices{})) {
                if (packed_outer(steps, Indices{}))
                    run<true, true>(args, dimensions, steps, core, loop_data, n);
                else if (!run_with_one_fixed(args, dimensions, steps, core, loop_data, n,
                                             std::make_index_sequence<std::size_t(nin)>{}))
                    run<true, false>(args, dimensions, steps, core, loop_data, n);
                return;
            }
        }
        run<false, false>(args, dimensions, steps, core, loop_data, n);
    }

  private:
    template <std::size_t... I> static constexpr std::array<char, sizeof...(I)> npy_types(std::index_sequence<I...>)
    {
        return {ArgLayout<I>::npy_type...};
    }
    template <std::size_t... I> static constexpr std::array<int, sizeof...(I)> ncores(std::index_sequence<I...>)
    {
        return {ArgLayout<I>::ncore...};
    }

    template <std::size_t... I> static std::string make_signature(std::index_sequence<I...>)
    {
        std::string in, out;
        const auto append = [](std::string& list, const std::string& core) {
            list += (list.empty() ? "(" : ",(") + core + ")";
        };
        (append(is_output<Arg<I>> ? out : in, ArgLayout<I>::text()), ...);
        return in + "->" + out;
    }

    template <std::size_t... I> static bool packed_core(const npy_intp* core, std::index_sequence<I...>)
    {
        return (ArgLayout<I>::packed(core + core_offset(int(I))) && ...);
    }
    template <std::size_t... I> static bool packed_outer(const npy_intp* steps, std::index_sequence<I...>)
    {
        return ((steps[I] == ArgLayout<I>::size) && ...);
    }

    // One input broadcast over the others (stride 0: one quaternion rotating N
    // vectors, one translation for N transforms), everything else packed: that
    // input is read once, so the compiler can also compute what the kernel
    // derives from it alone (the normalized quaternion, say) once, outside the
    // loop. Returns false if no input is like that.
    template <std::size_t... F>
    static bool run_with_one_fixed(char** args, npy_intp const* dimensions, npy_intp const* steps,
                                   const npy_intp* core, const LoopData* data, npy_intp n, std::index_sequence<F...>)
    {
        return ((is_only_fixed<int(F)>(steps, Indices{}) &&
                 (run<true, true, int(F)>(args, dimensions, steps, core, data, n), true)) ||
                ...);
    }
    template <int Fixed, std::size_t... I> static bool is_only_fixed(const npy_intp* steps, std::index_sequence<I...>)
    {
        return ((steps[I] == (int(I) == Fixed ? 0 : ArgLayout<I>::size)) && ...);
    }

    template <bool PackedCore, bool PackedOuter, int Fixed = -1>
    static void run(char** args, npy_intp const* dimensions, npy_intp const* steps, const npy_intp* core,
                    const LoopData* data, npy_intp n)
    {
        run_indexed<PackedCore, PackedOuter, Fixed>(args, dimensions, steps, core, data, n, Indices{});
    }

    // QIO_INLINE_ALL: the whole kernel is inlined into the loop, so that its
    // arithmetic is scheduled across items (compilers give up inlining the
    // larger kernels, slerp and from_matrix, on their own).
    template <bool PackedCore, bool PackedOuter, int Fixed, std::size_t... I>
    QIO_INLINE_ALL static void run_indexed(char** args, npy_intp const* dimensions, npy_intp const* steps,
                                           const npy_intp* core, const LoopData* data, npy_intp n,
                                           std::index_sequence<I...>)
    {
        if (n <= 0) return;
        char* ptr[] = {args[I]...};
        const npy_intp step[] = {(int(I) == Fixed ? 0 : PackedOuter ? ArgLayout<I>::size : steps[I])...};
        // The length of each operand's variable dimension (unused for fixed ones).
        const npy_intp length[] = {(ArgLayout<I>::fixed ? 0 : dimensions[1 + data->dim_index[I]])...};
        // NumPy copies inputs that overlap an output, so a fixed input cannot
        // change while the loop writes.
        const std::tuple<Value<Arg<I>>...> first{
            load<PackedCore, Arg<I>>(ptr[I], core + core_offset(int(I)), length[I])...};
        // The parameters as a local copy: read through the loop data's pointer,
        // they could (for all the compiler knows) change with every store to the
        // outputs, and what the kernel derives from them could not leave the loop.
        const auto parameters = loaded_parameters(data);
        // A staged kernel's first stage, where its first input is the fixed one.
        constexpr bool staged = Fixed == 0 && Staged<Kernel>::defined;
        const auto prepared = prepare_fixed<staged>(first);
        const auto one_item = [&] {
            std::tuple<Value<Arg<I>>...> values{
                (int(I) == Fixed ? std::get<I>(first)
                                 : load<PackedCore, Arg<I>>(ptr[I], core + core_offset(int(I)), length[I]))...};
            if constexpr (staged)
                apply_prepared(prepared, values, std::make_index_sequence<std::size_t(nargs - 1)>{});
            else if constexpr (has_parameters)
                Kernel(parameters, std::get<I>(values)...);
            else
                Kernel(std::get<I>(values)...);
            (store<PackedCore, Arg<I>>(ptr[I], core + core_offset(int(I)), std::get<I>(values)), ...);
            ((ptr[I] += step[I]), ...);
        };
        npy_intp item = 0;
#if QIO_HAS_LANES
        // (A staged kernel's second stage alone, one matrix product per item
        // say, runs one item at a time: the compiler vectorizes that loop as
        // it is, and lanes measured slower.)
        if constexpr (PackedCore && PackedOuter && has_lane_kernel<LaneKernel> && !staged) {
            constexpr int W = lane_width<Scalar>;
            // The fixed input is checked once, and in lanes it is the same in each.
            bool fixed_in_range = true;
            if constexpr (Fixed >= 0) fixed_in_range = fixed_input_in_range<Fixed>(first);
            const auto fixed_lanes = broadcast_fixed<W, Fixed>(first);
            while (fixed_in_range && item + W <= n) {
                item += W * run_blocks<W, Fixed>(ptr, step, fixed_lanes, (n - item) / W, Indices{});
                // A block out of the safe range, or none left.
                for (int j = 0; j < W && item < n; ++j, ++item) one_item();
            }
        }
#endif
        for (; item < n; ++item) one_item();
    }

#if QIO_HAS_LANES
    template <std::size_t I> static constexpr bool is_float_input()
    {
        return !is_output<Arg<I>> && std::is_same_v<typename ArgLayout<I>::Scalar, Scalar>;
    }

    template <int Fixed, class Tuple> static bool fixed_input_in_range(const Tuple& first)
    {
        using V = Value<Arg<std::size_t(Fixed)>>;
        return in_safe_range<Scalar, 1>(load_lanes<1, V>(reinterpret_cast<const char*>(&std::get<std::size_t(Fixed)>(first))));
    }

    // Every float input of a block in the safe range (lanes.hpp); the fixed
    // input is checked once (fixed_input_in_range), outputs are not read.
    template <int W, int Fixed, std::size_t... I, class Tuple>
    static bool block_in_range(const Tuple& values, std::index_sequence<I...>)
    {
        return (input_in_range<W, Fixed, I>(std::get<I>(values)) && ...);
    }
    template <int W, int Fixed, std::size_t I, class L> static bool input_in_range(const L& value)
    {
        if constexpr (is_float_input<I>() && int(I) != Fixed)
            return in_safe_range<Scalar, W>(value);
        else
            return true;
    }

    // W packed items into lanes: component c of item i goes to lane i of
    // component c (a transpose of W x N numbers), and back for a store.
    template <int W> using LaneVector = typename Lanes<Scalar, W>::Vector;
    template <int W, class V> static typename LaneOf<V, W>::type load_lanes(const char* p)
    {
        using L = typename LaneOf<V, W>::type;
        constexpr int N = int(sizeof(V) / sizeof(Scalar));
        static_assert(sizeof(L) == W * sizeof(V), "a lane value is W values, component by component");
        const auto* items = reinterpret_cast<const Scalar*>(p);
        L lanes;
        if constexpr (N == 1) {
            // One vector load: a copy through memory (below) would be written in
            // halves and read whole, which the CPU cannot forward.
            const LaneVector<W> v = load_vector<W>(items);
            std::memcpy(&lanes, &v, sizeof lanes);
        }
        else if constexpr (shuffled<N, W>) {
            LaneVector<W> v[N], parts[N];
            for (int k = 0; k < N; ++k) v[k] = load_vector<W>(items + k * W);
            deinterleave<W, N>(v, parts);
            std::memcpy(&lanes, parts, sizeof lanes);
        }
        else {
            Scalar soa[N * W];
            for (int c = 0; c < N; ++c)
                for (int i = 0; i < W; ++i) soa[c * W + i] = items[i * N + c];
            std::memcpy(&lanes, soa, sizeof lanes);
        }
        return lanes;
    }
    template <int W, class V> static void store_lanes(char* p, const typename LaneOf<V, W>::type& lanes)
    {
        constexpr int N = int(sizeof(V) / sizeof(Scalar));
        LaneVector<W> parts[N];
        std::memcpy(parts, &lanes, sizeof parts);
        auto* items = reinterpret_cast<Scalar*>(p);
        if constexpr (N == 1) {
            store_vector<W>(items, parts[0]);
        }
        else if constexpr (shuffled<N, W>) {
            LaneVector<W> v[N];
            interleave<W, N>(parts, v);
            for (int k = 0; k < N; ++k) store_vector<W>(items + k * W, v[k]);
        }
        else {
            for (int i = 0; i < W; ++i)
                for (int c = 0; c < N; ++c) items[i * N + c] = parts[c][i];
        }
    }
    // Whether W packed values of N numbers are (de)interleaved in registers:
    // quaternions in four lanes by transpose4, 3-vectors and quaternions in
    // other widths by shuffles where the compiler has them (the rest is copied
    // through memory).
    template <int N, int W>
    static constexpr bool shuffled = (N == 4 && W == 4) || (QIO_HAS_SHUFFLE && (N == 3 || N == 4) && W > 1);
    template <int W, int N> static void deinterleave(const LaneVector<W>* v, LaneVector<W>* parts)
    {
        if constexpr (N == 4 && W == 4) transpose4(v, parts);
#if QIO_HAS_SHUFFLE
        else if constexpr (N == 3) deinterleave3<W>(v, parts, std::make_index_sequence<std::size_t(W)>{});
        else deinterleave4<W>(v, parts, std::make_index_sequence<std::size_t(W)>{});
#endif
    }
    template <int W, int N> static void interleave(const LaneVector<W>* parts, LaneVector<W>* v)
    {
        if constexpr (N == 4 && W == 4) transpose4(parts, v);  // its own inverse
#if QIO_HAS_SHUFFLE
        else if constexpr (N == 3) interleave3<W>(parts, v, std::make_index_sequence<std::size_t(W)>{});
        else interleave4<W>(parts, v, std::make_index_sequence<std::size_t(W)>{});
#endif
    }
    // A vector from (to) W numbers with only the numbers' own alignment.
    template <int W> static LaneVector<W> load_vector(const Scalar* p)
    {
        typedef Scalar Unaligned __attribute__((vector_size(W * sizeof(Scalar)), aligned(sizeof(Scalar))));
        return *reinterpret_cast<const Unaligned*>(p);
    }
    template <int W> static void store_vector(Scalar* p, const LaneVector<W>& v)
    {
        typedef Scalar Unaligned __attribute__((vector_size(W * sizeof(Scalar)), aligned(sizeof(Scalar))));
        *reinterpret_cast<Unaligned*>(p) = v;
    }
    // The 4 x 4 transpose of four vectors of four (four quaternions of
    // doubles with AVX2), in eight shuffles; its own inverse.
    template <class Vector> static void transpose4(const Vector* a, Vector* r)
    {
#if QIO_HAS_SHUFFLE
        const Vector t0 = __builtin_shufflevector(a[0], a[1], 0, 4, 2, 6);
        const Vector t1 = __builtin_shufflevector(a[0], a[1], 1, 5, 3, 7);
        const Vector t2 = __builtin_shufflevector(a[2], a[3], 0, 4, 2, 6);
        const Vector t3 = __builtin_shufflevector(a[2], a[3], 1, 5, 3, 7);
        r[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
        r[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
        r[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
        r[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
#else
        Scalar t[16];
        for (int c = 0; c < 4; ++c)
            for (int i = 0; i < 4; ++i) t[c * 4 + i] = a[i][c];
        std::memcpy(r, t, sizeof t);
#endif
    }
#if QIO_HAS_SHUFFLE
    // Three vectors v of W packed 3-vectors (x0 y0 z0 x1 ...) to their x, y and
    // z lanes, and back, in two shuffles each: the element e = 3 i + c of the
    // packed row (lane i of component c) is in vector e / W. The first shuffle
    // takes what lies in the first two vectors, the second the rest from the
    // third (index 0 where a lane is filled by the other shuffle).
    static constexpr int from_first_two(int e, int W) { return e < 2 * W ? e : 0; }
    static constexpr int then_third(int e, int j, int W) { return e < 2 * W ? j : e - W; }
    template <int W, std::size_t... J>
    static void deinterleave3(const LaneVector<W>* v, LaneVector<W>* parts, std::index_sequence<J...>)
    {
        for_each_component<3>([&](auto c) {
            constexpr int C = decltype(c)::value;
            const LaneVector<W> t = __builtin_shufflevector(v[0], v[1], from_first_two(3 * int(J) + C, W)...);
            parts[C] = __builtin_shufflevector(t, v[2], then_third(3 * int(J) + C, int(J), W)...);
        });
    }
    // Element e = k W + j of the packed row is component e % 3 of lane e / 3:
    // the first shuffle takes the x and y components, the second the z ones.
    static constexpr int x_or_y(int e, int W) { return e % 3 == 0 ? e / 3 : e % 3 == 1 ? W + e / 3 : 0; }
    static constexpr int then_z(int e, int j, int W) { return e % 3 == 2 ? W + e / 3 : j; }
    template <int W, std::size_t... J>
    static void interleave3(const LaneVector<W>* parts, LaneVector<W>* v, std::index_sequence<J...>)
    {
        for_each_component<3>([&](auto k) {
            constexpr int K = decltype(k)::value;
            const LaneVector<W> t = __builtin_shufflevector(parts[0], parts[1], x_or_y(K * W + int(J), W)...);
            v[K] = __builtin_shufflevector(t, parts[2], then_z(K * W + int(J), int(J), W)...);
        });
    }
    // The same for four vectors of W packed quaternions (where W is not 4, which
    // transpose4 does in fewer shuffles): the first two vectors hold the
    // elements e < 2 W, the other two the rest; one shuffle of each pair, and
    // one of the two results.
    static constexpr int in_pair(int e, int pair, int W) { return e / (2 * W) == pair ? e % (2 * W) : 0; }
    static constexpr int of_pairs(int e, int i, int W) { return e < 2 * W ? i : W + i; }
    template <int W, std::size_t... J>
    static void deinterleave4(const LaneVector<W>* v, LaneVector<W>* parts, std::index_sequence<J...>)
    {
        for_each_component<4>([&](auto c) {
            constexpr int C = decltype(c)::value;
            const LaneVector<W> a = __builtin_shufflevector(v[0], v[1], in_pair(4 * int(J) + C, 0, W)...);
            const LaneVector<W> b = __builtin_shufflevector(v[2], v[3], in_pair(4 * int(J) + C, 1, W)...);
            parts[C] = __builtin_shufflevector(a, b, of_pairs(4 * int(J) + C, int(J), W)...);
        });
    }
    // Element e = k W + j of the packed row is component e % 4 of lane e / 4:
    // w and x from one shuffle, y and z from another, then one of the two.
    static constexpr int of_components(int e, int first, int W)
    {
        return e % 4 == first ? e / 4 : e % 4 == first + 1 ? W + e / 4 : 0;
    }
    static constexpr int of_halves(int e, int j, int W) { return e % 4 < 2 ? j : W + j; }
    template <int W, std::size_t... J>
    static void interleave4(const LaneVector<W>* parts, LaneVector<W>* v, std::index_sequence<J...>)
    {
        for_each_component<4>([&](auto k) {
            constexpr int K = decltype(k)::value;
            const LaneVector<W> a = __builtin_shufflevector(parts[0], parts[1], of_components(K * W + int(J), 0, W)...);
            const LaneVector<W> b = __builtin_shufflevector(parts[2], parts[3], of_components(K * W + int(J), 2, W)...);
            v[K] = __builtin_shufflevector(a, b, of_halves(K * W + int(J), int(J), W)...);
        });
    }
    template <int N, class F> static void for_each_component(F&& f)
    {
        for_each_index(f, std::make_index_sequence<std::size_t(N)>{});
    }
    template <class F, std::size_t... C> static void for_each_index(F& f, std::index_sequence<C...>)
    {
        (f(std::integral_constant<int, int(C)>{}), ...);
    }
#endif
    // One value in every lane.
    template <int W, class V> static typename LaneOf<V, W>::type broadcast(const V& value)
    {
        using L = typename LaneOf<V, W>::type;
        constexpr int N = int(sizeof(V) / sizeof(Scalar));
        Scalar components_of[N], soa[N * W];
        std::memcpy(components_of, &value, sizeof components_of);
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) soa[c * W + i] = components_of[c];
        L lanes;
        std::memcpy(&lanes, soa, sizeof lanes);
        return lanes;
    }

    // The fixed input in every lane (0 if there is none).
    template <int W, int Fixed, class Tuple> static auto broadcast_fixed(const Tuple& first)
    {
        if constexpr (Fixed >= 0)
            return broadcast<W>(std::get<std::size_t(Fixed)>(first));
        else
            return 0;  // unused
    }

    // Up to `blocks` blocks of W items in lanes, as long as their inputs are in
    // the safe range; returns how many it ran, and advances ptr past them.
    // Out of line, so that the loop over blocks holds nothing but the lane path.
    template <int W, int Fixed, class F, std::size_t... I>
    QIO_NOINLINE QIO_INLINE_ALL static npy_intp run_blocks(char** ptr, const npy_intp* step, const F& fixed_lanes,
                                                           npy_intp blocks, std::index_sequence<I...>)
    {
        char* p[] = {ptr[I]...};
        npy_intp done = 0;
        for (; done < blocks && run_block<W, Fixed>(p, fixed_lanes, Indices{}); ++done)
            ((p[I] += W * step[I]), ...);
        ((ptr[I] = p[I]), ...);
        return done;
    }

    // One block of W items in lanes, if its inputs are in the safe range;
    // false (nothing stored) if not, and the caller runs them one by one.
    template <int W, int Fixed, class F, std::size_t... I>
    static bool run_block(char* const* ptr, const F& fixed_lanes, std::index_sequence<I...>)
    {
        // Every input of the block is loaded before any output is stored, so
        // out= may be one of the inputs.
        std::tuple<typename LaneOf<Value<Arg<I>>, W>::type...> values{
            lane_operand<W, Fixed, I>(ptr[I], fixed_lanes)...};
        if (!block_in_range<W, Fixed>(values, Indices{})) return false;
        LaneKernel(std::get<I>(values)...);
        (store_lane_operand<W, I>(ptr[I], std::get<I>(values)), ...);
        return true;
    }
    template <int W, int Fixed, std::size_t I, class F>
    static typename LaneOf<Value<Arg<I>>, W>::type lane_operand(const char* p, const F& fixed_lanes)
    {
        using L = typename LaneOf<Value<Arg<I>>, W>::type;
        if constexpr (is_output<Arg<I>>)
            return L{};
        else if constexpr (int(I) == Fixed)
            return fixed_lanes;
        else
            return load_lanes<W, Value<Arg<I>>>(p);
    }
    template <int W, std::size_t I> static void store_lane_operand(char* p, const typename LaneOf<Value<Arg<I>>, W>::type& v)
    {
        if constexpr (is_output<Arg<I>>) store_lanes<W, Value<Arg<I>>>(p, v);
    }
#endif

    template <bool IsStaged, class Tuple> static auto prepare_fixed(const Tuple& first)
    {
        if constexpr (IsStaged)
            return Staged<Kernel>::prepare(std::get<0>(first));
        else
            return 0;  // unused
    }
    template <class P, class Tuple, std::size_t... J>
    static void apply_prepared(const P& prepared, Tuple& values, std::index_sequence<J...>)
    {
        Staged<Kernel>::apply(prepared, std::get<J + 1>(values)...);
    }

    static auto loaded_parameters(const LoopData* data)
    {
        if constexpr (has_parameters)
            return *static_cast<const ParameterType*>(data->parameters);
        else
            return 0;  // unused
    }

    template <bool PackedCore, class P> static Value<P> load(const char* p, const npy_intp* core, npy_intp length)
    {
        if constexpr (is_output<P> && !Layout<Value<P>>::is_view)
            return Value<P>{};  // outputs are only written
        else
            return Layout<Value<P>>::template load<PackedCore>(p, core, length);
    }
    template <bool PackedCore, class P> static void store(char* p, const npy_intp* core, const Value<P>& v)
    {
        if constexpr (is_output<P>) Layout<Value<P>>::template store<PackedCore>(p, core, v);
    }
};

}  // namespace qio
