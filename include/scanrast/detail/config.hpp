#pragma once
// Included first by every public header: one clear message for a compiler
// that is not in C++20 mode, instead of pages of template errors.

#if defined(_MSVC_LANG)
#define SCANRAST_CPLUSPLUS _MSVC_LANG
#else
#define SCANRAST_CPLUSPLUS __cplusplus
#endif
// GCC and clang go on compiling after #error, so every header's body is
// inside #if SCANRAST_CXX20: the #error is the only error.
#if SCANRAST_CPLUSPLUS < 202002L
#error "scanrast needs C++20: compile with -std=c++20 (or /std:c++20)"
#define SCANRAST_CXX20 0
#else
#define SCANRAST_CXX20 1
#endif

// The shared rules (setup.hpp, framebuffer.hpp) are templates that the fast
// path instantiates with its lane types inside target regions (see
// fast/foreach_pass.hpp). A template defined outside a region gets no
// instruction set, so it must be inlined into the lanes' code that calls it;
// and it takes lanes by reference: GCC notes (-Wpsabi, which no pragma
// silences) a function without AVX that takes 32-byte lanes by value.
#if defined(__GNUC__)
#define SCANRAST_RULE [[gnu::always_inline]] constexpr
#else
#define SCANRAST_RULE constexpr
#endif
