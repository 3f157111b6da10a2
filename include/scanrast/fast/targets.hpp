#pragma once
// Which instruction sets the fast path is compiled for, and which one this
// CPU runs. The fast path is written once over lane types
// (fast/pass/lanes.hpp) and compiled once per "pass", each in a namespace
// of its own with the target attributes of its instruction set, as Highway
// and simdjson do; the widest pass the CPU runs is picked at first use
// (fast/dispatch.hpp). No -m flags are needed on the consumer's side.
//
//   width  namespace  instruction set
//   16     avx512     AVX-512 F, BW, DQ, VL, CD (with the avx2 pass's)
//    8     avx2       AVX2, FMA, BMI1, BMI2 and POPCNT (every AVX2 CPU has
//                     the last three; without them std::popcount is a call)
//    4     sse2       SSE2 (every x86-64 CPU)
//    1     scalar     none
//
// Macros a consumer may define before including scanrast:
//   SCANRAST_DISPATCH=0        one pass only, for the instruction set the
//                              compiler targets (-march=native builds lose
//                              nothing and compile faster). Default 1 on
//                              x86-64 with GCC or clang, 0 elsewhere.
//   SCANRAST_SIMD_WIDTH=N      compile only width N (implies SCANRAST_DISPATCH=0;
//                              N must be one the compiler targets).
//   SCANRAST_DISPATCH_SKIP_16, SCANRAST_DISPATCH_SKIP_8
//                              leave a wide pass out (shorter compiles, for
//                              programs that never run on such CPUs).
//   SCANRAST_DISPATCH_SCALAR=1 also compile the scalar pass (for tests: on
//                              x86-64 it is never the widest a CPU runs).
//   SCANRAST_EXTERN_FAST_PATH=1
//                              the fast path's own code (its rasterizers and
//                              built-in programs, every pass: about 40 s of
//                              a GCC -O2 compile) is not compiled here but in
//                              the one translation unit of the program that
//                              also defines SCANRAST_FAST_PATH_INSTANCE=1.
//                              For programs with many translation units that
//                              draw; every unit must define it alike (and
//                              the same passes). User programs
//                              (program_passes.hpp) are compiled where they
//                              are included, as without it.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <cstddef>
#include <cstdint>

// The width the compiler targets: what one pass would be built for without
// target attributes (every feature of the pass enabled by the flags).
#if defined(__AVX2__) && defined(__FMA__) && defined(__BMI__) && defined(__BMI2__) && defined(__POPCNT__)
#define SCANRAST_TARGET_AVX2 1
#else
#define SCANRAST_TARGET_AVX2 0
#endif
#if SCANRAST_TARGET_AVX2 && defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && \
    defined(__AVX512VL__) && defined(__AVX512CD__)
#define SCANRAST_TARGET_WIDTH 16
#elif SCANRAST_TARGET_AVX2
#define SCANRAST_TARGET_WIDTH 8
#elif defined(__SSE2__) || defined(_M_X64)
#define SCANRAST_TARGET_WIDTH 4
#else
#define SCANRAST_TARGET_WIDTH 1
#endif

#if !defined(SCANRAST_DISPATCH)
#if defined(SCANRAST_SIMD_WIDTH)
#define SCANRAST_DISPATCH 0
#elif defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(_MSC_VER)
#define SCANRAST_DISPATCH 1
#else
#define SCANRAST_DISPATCH 0
#endif
#endif

#if SCANRAST_DISPATCH && !(defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)))
#error "SCANRAST_DISPATCH=1 needs GCC or clang on x86-64; define SCANRAST_DISPATCH=0"
#endif

// The passes compiled: SCANRAST_PASS_BUILT_<width>, and SCANRAST_STATIC_WIDTH,
// the one compiled without target attributes (fast::native).
#if SCANRAST_DISPATCH
#if defined(SCANRAST_SIMD_WIDTH)
#error "SCANRAST_SIMD_WIDTH compiles one width: it needs SCANRAST_DISPATCH=0 (or SCANRAST_DISPATCH undefined)"
#endif
#define SCANRAST_STATIC_WIDTH SCANRAST_TARGET_WIDTH
#if defined(SCANRAST_DISPATCH_SKIP_16) && SCANRAST_STATIC_WIDTH != 16
#define SCANRAST_PASS_BUILT_16 0
#else
#define SCANRAST_PASS_BUILT_16 1
#endif
#if defined(SCANRAST_DISPATCH_SKIP_8) && SCANRAST_STATIC_WIDTH != 8
#define SCANRAST_PASS_BUILT_8 0
#else
#define SCANRAST_PASS_BUILT_8 1
#endif
#define SCANRAST_PASS_BUILT_4 1
#if defined(SCANRAST_DISPATCH_SCALAR) && SCANRAST_DISPATCH_SCALAR
#define SCANRAST_PASS_BUILT_1 1
#else
#define SCANRAST_PASS_BUILT_1 0
#endif
#else
#if defined(SCANRAST_SIMD_WIDTH)
#if SCANRAST_SIMD_WIDTH != 16 && SCANRAST_SIMD_WIDTH != 8 && SCANRAST_SIMD_WIDTH != 4 && SCANRAST_SIMD_WIDTH != 1
#error "SCANRAST_SIMD_WIDTH must be 16, 8, 4 or 1"
#elif SCANRAST_SIMD_WIDTH > SCANRAST_TARGET_WIDTH
#error \
    "SCANRAST_SIMD_WIDTH is wider than the compiler targets (8 needs AVX2, FMA, BMI1, BMI2 and POPCNT, 16 also AVX-512 F/BW/DQ/VL/CD: -march=...)"
#endif
#define SCANRAST_STATIC_WIDTH SCANRAST_SIMD_WIDTH
#else
#define SCANRAST_STATIC_WIDTH SCANRAST_TARGET_WIDTH
#endif
#define SCANRAST_PASS_BUILT_16 (SCANRAST_STATIC_WIDTH == 16)
#define SCANRAST_PASS_BUILT_8 (SCANRAST_STATIC_WIDTH == 8)
#define SCANRAST_PASS_BUILT_4 (SCANRAST_STATIC_WIDTH == 4)
#define SCANRAST_PASS_BUILT_1 (SCANRAST_STATIC_WIDTH == 1)
#endif

// SCANRAST_FAST_PATH_EXTERN: this unit only declares the fast path's own
// entry points; SCANRAST_FAST_PATH_LINKAGE: how the unit that compiles
// them defines them (inline in every unit, or once).
#if defined(SCANRAST_FAST_PATH_INSTANCE) && SCANRAST_FAST_PATH_INSTANCE
#define SCANRAST_FAST_PATH_EXTERN 0
#define SCANRAST_FAST_PATH_LINKAGE
#elif defined(SCANRAST_EXTERN_FAST_PATH) && SCANRAST_EXTERN_FAST_PATH
#define SCANRAST_FAST_PATH_EXTERN 1
#define SCANRAST_FAST_PATH_LINKAGE
#else
#define SCANRAST_FAST_PATH_EXTERN 0
#define SCANRAST_FAST_PATH_LINKAGE inline
#endif

// Every pass's intrinsics are declared before the first target region:
// a header first included inside one would get its instruction set.
#if defined(__x86_64__) || defined(_M_X64) || defined(__SSE2__)
// GCC 12's AVX-512 intrinsics initialise their undefined vectors from
// themselves, which -Wuninitialized reports wherever they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

// The lane code's short helpers (row moves, rcp, clamp01, the span loops'
// per-pixel steps) must be inlined: GCC would call some of them, passing
// the lanes through memory.
#if defined(__GNUC__)
#define SCANRAST_LANE_INLINE [[gnu::always_inline]] inline
#else
#define SCANRAST_LANE_INLINE inline
#endif
#define SCANRAST_ROWS_INLINE SCANRAST_LANE_INLINE

// Before a loop of a few fixed steps over an array of lanes (the K batches
// lit side by side, a triangle's 3 edges, the interpolation planes): fully
// unrolled, the lanes stay in registers. GCC unrolls such loops at -O3 (loop
// peeling) but not at -O2, where they ran through the stack: dense drew 20 %
// slower at -O2 than at -O3 without this.
#if defined(__clang__)
#define SCANRAST_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define SCANRAST_UNROLL _Pragma("GCC unroll 16")
#else
#define SCANRAST_UNROLL
#endif

namespace scanrast::fast {

// Whether this CPU (and its operating system, which must save the wider
// registers) runs the pass of `width`. __builtin_cpu_supports reads CPUID
// and XGETBV: it reports AVX and AVX-512 features only where the OS
// enables their registers. cmake/scanrastCpuFeatures.cmake lists the same
// features by /proc/cpuinfo's names, for configure time: keep the two in step.
inline bool cpu_runs(int width) noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();  // may run before static constructors
    switch (width) {
        case 16:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
                   __builtin_cpu_supports("avx512cd") && cpu_runs(8);
        case 8:
            return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                   __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
        case 4: return true;  // x86-64's baseline
        case 1: return true;
        default: return false;
    }
#else
    // One pass, for what the compiler targets: it runs wherever the program does.
    return width == SCANRAST_STATIC_WIDTH || width == 1;
#endif
}

// What a pass needs of the CPU, for messages.
inline const char* pass_requirement(int width) noexcept {
    switch (width) {
        case 16: return "AVX-512 F, BW, DQ, VL and CD, AVX2, FMA, BMI1, BMI2 and POPCNT";
        case 8: return "AVX2, FMA, BMI1, BMI2 and POPCNT";
        case 4: return "SSE2";
        default: return "nothing";
    }
}

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
