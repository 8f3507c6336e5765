// Which instruction-set targets this CPU runs: for the CPU dispatch (the
// builds of the core, see meson.build) and the module quaternio._cpu.
// Compiled for the baseline only (entry.cpp, cpu.cpp), and static, so that no
// copy compiled for a wider target can stand in for it.
#pragma once

#include <cstring>

namespace qio {

// Whether this CPU (and its operating system, which must save the wide
// registers) runs code compiled for `target` ("baseline", "x86-64-v3",
// "x86-64-v4"). The compiler's runtime reads CPUID and XGETBV once.
static inline bool cpu_runs(const char* target)
{
    if (std::strcmp(target, "baseline") == 0) return true;
#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
#if defined(__clang__) || __GNUC__ < 12
    // What -march=x86-64-v3 and -v4 add to the baseline that code compiled for
    // them uses, by feature (compilers before GCC 12 do not know the levels).
    const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                    __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
    const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                    __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                    __builtin_cpu_supports("avx512vl");
#else
    const bool v3 = __builtin_cpu_supports("x86-64-v3");
    const bool v4 = __builtin_cpu_supports("x86-64-v4");
#endif
    if (std::strcmp(target, "x86-64-v3") == 0) return v3;
    if (std::strcmp(target, "x86-64-v4") == 0) return v4;
#endif
    return false;
}

}  // namespace qio
