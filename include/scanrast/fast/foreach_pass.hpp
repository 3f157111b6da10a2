// Compiles the header named by SCANRAST_PASS_INCLUDE once per pass of the
// fast path (see fast/targets.hpp), as Highway's foreach_target.h does:
//
//   #define SCANRAST_PASS_INCLUDE "myproject/my_kernels.hpp"
//   #include <scanrast/fast/foreach_pass.hpp>
//
// The name is included from scanrast/fast/pass/one_pass.hpp: give it as a
// path from a directory of the include path (as <...> would find it).
//
// For each pass the header sees, and may use:
//   SCANRAST_PASS_WIDTH  16, 8, 4 or 1
//   SCANRAST_PASS_NS     avx512, avx2, sse2 or scalar: write its code in
//                        namespace SCANRAST_PASS_NS (or nested in one of
//                        scanrast's: scanrast::fast::SCANRAST_PASS_NS holds
//                        the lane types, simd::F, simd::I, simd::M)
//   SCANRAST_PASS_ATTR   the target attribute; GCC does not give a target
//                        region's instruction set to a friend function
//                        defined in a class, so such friends need it
//   SCANRAST_PASS_AVX512 1 in the avx512 pass (AVX-512 F, BW, DQ, VL and
//                        CD, all of them), else 0
// and is compiled inside a target region: every function it defines gets
// the pass's instruction set. A template defined outside the region gets
// none, even when instantiated inside it, so everything that touches lanes
// must be defined in the included header (or be always inlined into it).
// Include every other header before this one: a header first included
// inside a region would get its instruction set. No include guard: it runs
// again for each SCANRAST_PASS_INCLUDE.

#include "targets.hpp"

#if SCANRAST_CXX20
#if !defined(SCANRAST_PASS_INCLUDE)
#error "define SCANRAST_PASS_INCLUDE (the header to compile per pass) before including fast/foreach_pass.hpp"
#else

#if SCANRAST_PASS_BUILT_16
#define SCANRAST_PASS_WIDTH 16
#define SCANRAST_PASS_NS avx512
#define SCANRAST_PASS_TARGET "avx512f,avx512bw,avx512dq,avx512vl,avx512cd,avx2,fma,bmi,bmi2,popcnt"
#define SCANRAST_PASS_AVX512 1
#include "pass/one_pass.hpp"
#endif

#if SCANRAST_PASS_BUILT_8
#define SCANRAST_PASS_WIDTH 8
#define SCANRAST_PASS_NS avx2
#define SCANRAST_PASS_TARGET "avx2,fma,bmi,bmi2,popcnt"
#define SCANRAST_PASS_AVX512 0
#include "pass/one_pass.hpp"
#endif

// SSE2 and scalar: x86-64's baseline, no target.
#if SCANRAST_PASS_BUILT_4
#define SCANRAST_PASS_WIDTH 4
#define SCANRAST_PASS_NS sse2
#define SCANRAST_PASS_AVX512 0
#include "pass/one_pass.hpp"
#endif

#if SCANRAST_PASS_BUILT_1
#define SCANRAST_PASS_WIDTH 1
#define SCANRAST_PASS_NS scalar
#define SCANRAST_PASS_AVX512 0
#include "pass/one_pass.hpp"
#endif

#undef SCANRAST_PASS_INCLUDE
#endif  // defined(SCANRAST_PASS_INCLUDE)
#endif  // SCANRAST_CXX20
