#pragma once
// Included first by every public header: one clear message for a compiler
// that is not in C++20 mode, instead of pages of template errors.

#if defined(_MSVC_LANG)
#define SCANRAST_CPLUSPLUS _MSVC_LANG
#else
#define SCANRAST_CPLUSPLUS __cplusplus
#endif
#if SCANRAST_CPLUSPLUS < 202002L
#error "scanrast needs C++20: compile with -std=c++20 (or /std:c++20)"
#endif
