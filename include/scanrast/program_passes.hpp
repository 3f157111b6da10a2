// Compiles one user program (program.hpp) for every SIMD pass of this
// build and for the reference, and makes scanrast::draw() find it by its
// Uniforms type:
//
//   #define SCANRAST_PROGRAM Toon                      // the program's struct
//   #define SCANRAST_PROGRAM_FILE "toon_program.hpp"   // the header defining it
//   #include <scanrast/program_passes.hpp>
//
// The program header has no include guard and includes nothing itself:
// include what it needs (and <scanrast/scanrast.hpp>, for draw()) before
// this header. It is compiled once per pass,
// in namespace scanrast_programs::<pass> (avx512, avx2, sse2, scalar). Do
// this once per program in a program (several translation units may each
// do it: the definitions are inline). Each program needs its own Uniforms
// type. No include guard: it runs again for each program.

#include "fast/dispatch.hpp"

#if SCANRAST_CXX20
#if !defined(SCANRAST_PROGRAM) || !defined(SCANRAST_PROGRAM_FILE)
#error \
    "define SCANRAST_PROGRAM (the program's struct) and SCANRAST_PROGRAM_FILE (its header) before including scanrast/program_passes.hpp"
#else

#define SCANRAST_PASS_INCLUDE "program_user.hpp"
#include "fast/foreach_pass.hpp"

// The reference runs a program one vertex and one pixel at a time, in the
// first lane of the narrowest pass built (scalar where it is built).
#if SCANRAST_PASS_BUILT_1
#define SCANRAST_PROGRAM_REFERENCE_PASS scalar
#elif SCANRAST_PASS_BUILT_4
#define SCANRAST_PROGRAM_REFERENCE_PASS sse2
#elif SCANRAST_PASS_BUILT_8
#define SCANRAST_PROGRAM_REFERENCE_PASS avx2
#else
#define SCANRAST_PROGRAM_REFERENCE_PASS avx512
#endif

// The program's key: its Uniforms type (the built-in programs name theirs,
// SCANRAST_BUILTIN_PROGRAM_UNIFORMS, from fast/dispatch.hpp).
#if defined(SCANRAST_BUILTIN_PROGRAM_UNIFORMS)
#define SCANRAST_PROGRAM_KEY SCANRAST_BUILTIN_PROGRAM_UNIFORMS
#define SCANRAST_PROGRAM_TABLE_EXTERN SCANRAST_FAST_PATH_EXTERN
#define SCANRAST_PROGRAM_TABLE_LINKAGE SCANRAST_FAST_PATH_LINKAGE
#else
#define SCANRAST_PROGRAM_KEY scanrast_programs::SCANRAST_PROGRAM_REFERENCE_PASS::SCANRAST_PROGRAM::Uniforms
#define SCANRAST_PROGRAM_TABLE_EXTERN 0
#define SCANRAST_PROGRAM_TABLE_LINKAGE inline
#endif

template <> struct scanrast::detail::ProgramTable<SCANRAST_PROGRAM_KEY> {
    static const ProgramKernels* for_width(int width) noexcept;
    static const ProgramKernels& reference() noexcept;
};

// A built-in program under SCANRAST_EXTERN_FAST_PATH: defined in the unit
// with SCANRAST_FAST_PATH_INSTANCE only (fast/targets.hpp).
#if !SCANRAST_PROGRAM_TABLE_EXTERN
SCANRAST_PROGRAM_TABLE_LINKAGE const scanrast::detail::ProgramKernels*
scanrast::detail::ProgramTable<SCANRAST_PROGRAM_KEY>::for_width(int width) noexcept {
#if SCANRAST_PASS_BUILT_16
    if (width == 16) return &scanrast::fast::avx512::program_kernels<scanrast_programs::avx512::SCANRAST_PROGRAM>;
#endif
#if SCANRAST_PASS_BUILT_8
    if (width == 8) return &scanrast::fast::avx2::program_kernels<scanrast_programs::avx2::SCANRAST_PROGRAM>;
#endif
#if SCANRAST_PASS_BUILT_4
    if (width == 4) return &scanrast::fast::sse2::program_kernels<scanrast_programs::sse2::SCANRAST_PROGRAM>;
#endif
#if SCANRAST_PASS_BUILT_1
    if (width == 1) return &scanrast::fast::scalar::program_kernels<scanrast_programs::scalar::SCANRAST_PROGRAM>;
#endif
    return nullptr;
}
SCANRAST_PROGRAM_TABLE_LINKAGE const scanrast::detail::ProgramKernels&
scanrast::detail::ProgramTable<SCANRAST_PROGRAM_KEY>::reference() noexcept {
    return scanrast::fast::SCANRAST_PROGRAM_REFERENCE_PASS::program_kernels<
        scanrast_programs::SCANRAST_PROGRAM_REFERENCE_PASS::SCANRAST_PROGRAM>;
}
#endif

#undef SCANRAST_PROGRAM_KEY
#undef SCANRAST_PROGRAM_TABLE_EXTERN
#undef SCANRAST_PROGRAM_TABLE_LINKAGE
#undef SCANRAST_BUILTIN_PROGRAM_UNIFORMS
#undef SCANRAST_PROGRAM_REFERENCE_PASS
#undef SCANRAST_PROGRAM
#undef SCANRAST_PROGRAM_FILE
#endif
#endif  // SCANRAST_CXX20
