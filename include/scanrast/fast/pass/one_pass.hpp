// One pass of fast/foreach_pass.hpp: SCANRAST_PASS_INCLUDE compiled with
// the pass's macros (SCANRAST_PASS_WIDTH, _NS, _AVX512 and, for the passes
// beyond x86-64's baseline, _TARGET), inside a target region when the
// compiler's flags do not already give the pass's instruction set. The
// pass's macros are undefined at the end. No include guard.

#define SCANRAST_PRAGMA_TEXT(x) _Pragma(#x)
#define SCANRAST_PRAGMA(x) SCANRAST_PRAGMA_TEXT(x)
#if defined(SCANRAST_PASS_TARGET)
#define SCANRAST_PASS_ATTR __attribute__((target(SCANRAST_PASS_TARGET)))
#if SCANRAST_STATIC_WIDTH < SCANRAST_PASS_WIDTH
#define SCANRAST_PASS_REGION 1
#else
#define SCANRAST_PASS_REGION 0
#endif
#else
#define SCANRAST_PASS_ATTR
#define SCANRAST_PASS_REGION 0
#endif

#if SCANRAST_PASS_REGION
#if defined(__clang__)
SCANRAST_PRAGMA(clang attribute push(__attribute__((target(SCANRAST_PASS_TARGET))), apply_to = function))
#else
SCANRAST_PRAGMA(GCC push_options)
SCANRAST_PRAGMA(GCC target(SCANRAST_PASS_TARGET))
#endif
#endif

#include SCANRAST_PASS_INCLUDE

#if SCANRAST_PASS_REGION
#if defined(__clang__)
SCANRAST_PRAGMA(clang attribute pop)
#else
SCANRAST_PRAGMA(GCC pop_options)
#endif
#endif

#undef SCANRAST_PASS_WIDTH
#undef SCANRAST_PASS_NS
#undef SCANRAST_PASS_TARGET
#undef SCANRAST_PASS_AVX512
#undef SCANRAST_PASS_ATTR
#undef SCANRAST_PASS_REGION
#undef SCANRAST_PRAGMA
#undef SCANRAST_PRAGMA_TEXT
