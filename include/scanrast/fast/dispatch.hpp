#pragma once
// The fast path compiled for every instruction set of fast/targets.hpp, and
// the choice among them: the widest this CPU runs, made once, at first use,
// unless the environment variable SCANRAST_SIMD_WIDTH (16, 8, 4 or 1) or
// set_simd_width() asks for another.

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <cstdlib>
#include <string>
#include <vector>

#include "../detail/config.hpp"
#if SCANRAST_CXX20
#include "../error.hpp"
#include "band.hpp"
#include "bin.hpp"
#include "raster.hpp"
#include "targets.hpp"
#include "vertex.hpp"
#include "../program.hpp"
#include "../texture.hpp"

namespace scanrast::fast {

// One pass's entry points: only width-independent types cross them.
struct Kernels {
    int width;
    const char* name;
    std::uint32_t (*vertex_stage)(FastDraw& d, std::size_t begin, std::size_t end);  // returns the or of the outcodes
    std::uint32_t (*light_indexed)(FastDraw& d, std::size_t begin, std::size_t end);
    void (*bin_chunk)(TriChunk& c, const PixelRect& scissor, int bands, std::uint32_t any_code);
    void (*draw_band)(const TriChunk& c, std::size_t band, const BandTarget& bt, ShadeCounts& counts);
};

}  // namespace scanrast::fast

#define SCANRAST_PASS_INCLUDE "kernels.hpp"  // found beside fast/pass/one_pass.hpp, which includes it
#include "foreach_pass.hpp"

namespace scanrast::fast {

// The pass compiled for the instruction set the compiler targets, with no
// target attributes: code built with the same flags (tests, benchmarks)
// may call its lane functions directly.
#if SCANRAST_STATIC_WIDTH == 16
namespace native = avx512;
#elif SCANRAST_STATIC_WIDTH == 8
namespace native = avx2;
#elif SCANRAST_STATIC_WIDTH == 4
namespace native = sse2;
#else
namespace native = scalar;
#endif

// The pass of `width` if this program has it, else null. With
// SCANRAST_EXTERN_FAST_PATH, compiled in the unit with
// SCANRAST_FAST_PATH_INSTANCE only (fast/targets.hpp): nothing else here
// refers to the passes' built-in code, so this unit does not compile it.
#if SCANRAST_FAST_PATH_EXTERN
const Kernels* compiled_kernels(int width) noexcept;
#else
SCANRAST_FAST_PATH_LINKAGE const Kernels* compiled_kernels(int width) noexcept {
    switch (width) {
#if SCANRAST_PASS_BUILT_16
        case 16: return &avx512::kernels;
#endif
#if SCANRAST_PASS_BUILT_8
        case 8: return &avx2::kernels;
#endif
#if SCANRAST_PASS_BUILT_4
        case 4: return &sse2::kernels;
#endif
#if SCANRAST_PASS_BUILT_1
        case 1: return &scalar::kernels;
#endif
        default: return nullptr;
    }
}
#endif

// Why the pass of `width` cannot run here, or "" when it can.
inline std::string kernels_problem(int width) {
    const std::string w = std::to_string(width);
    if (width != 16 && width != 8 && width != 4 && width != 1) return "SIMD width " + w + " is not 16, 8, 4 or 1";
    if (!compiled_kernels(width))
        return "SIMD width " + w + " was not compiled into this program" +
               (width == 1
                    ? " (define SCANRAST_DISPATCH_SCALAR=1)"
                    : " (see SCANRAST_DISPATCH and SCANRAST_DISPATCH_SKIP_" + w + " in scanrast/fast/targets.hpp)");
    if (!cpu_runs(width))
        return "SIMD width " + w + " needs " + pass_requirement(width) + ", which this CPU does not have";
    return {};
}

// The pass of `width`; throws scanrast::error naming why it cannot run.
inline const Kernels& kernels_for(int width) {
    const std::string problem = kernels_problem(width);
    if (!problem.empty()) throw error(problem);
    return *compiled_kernels(width);
}

// The widths this program has and this CPU runs, widest first.
inline std::vector<int> runnable_widths() {
    std::vector<int> out;
    for (const int w : {16, 8, 4, 1})
        if (kernels_problem(w).empty()) out.push_back(w);
    return out;
}

// The choice made at first use: SCANRAST_SIMD_WIDTH from the environment if
// set, else the widest runnable pass; `problem` says why the variable's
// width cannot be used.
struct KernelChoice {
    const Kernels* kernels = nullptr;
    std::string problem;
};
inline const KernelChoice& first_choice() {
    static const KernelChoice choice = [] {
        KernelChoice c;
        const char* env = std::getenv("SCANRAST_SIMD_WIDTH");
        if (env && *env) {
            const std::string s = env;
            const int w = s == "16" ? 16 : s == "8" ? 8 : s == "4" ? 4 : s == "1" ? 1 : 0;
            const std::string problem = w == 0 ? "is not 16, 8, 4 or 1" : kernels_problem(w);
            if (problem.empty())
                c.kernels = compiled_kernels(w);
            else
                c.problem = "environment variable SCANRAST_SIMD_WIDTH=" + s + (w == 0 ? " " : ": ") + problem;
            return c;
        }
        const std::vector<int> widths = runnable_widths();
        // Without dispatch on x86-64 the one pass is taken as runnable: the program needs its instructions anyway.
        c.kernels = compiled_kernels(widths.empty() ? SCANRAST_STATIC_WIDTH : widths.front());
        return c;
    }();
    return choice;
}
inline std::atomic<const Kernels*>& chosen_kernels() {
    static std::atomic<const Kernels*> set{nullptr};  // set_simd_width's, if any
    return set;
}

// The pass draws use: set_simd_width's, else the first choice. Throws
// scanrast::error when SCANRAST_SIMD_WIDTH names one that cannot run.
inline const Kernels& active_kernels() {
    if (const Kernels* k = chosen_kernels().load(std::memory_order_acquire)) return *k;
    const KernelChoice& c = first_choice();
    if (!c.kernels) throw error(c.problem);
    return *c.kernels;
}

}  // namespace scanrast::fast

namespace scanrast {

// The SIMD width the fast path draws with (16, 8, 4 or 1), and its
// instruction set's name ("avx512", "avx2", "sse2", "scalar"). Throws
// scanrast::error if the environment variable SCANRAST_SIMD_WIDTH asks for
// one this program or CPU cannot run.
inline int simd_width() { return fast::active_kernels().width; }
inline const char* simd_name() { return fast::active_kernels().name; }

// The widths this program was compiled for that this CPU runs, widest first.
inline std::vector<int> available_simd_widths() { return fast::runnable_widths(); }

// Chooses the width for Renderers made from now on (draw() uses one per
// thread, made again when the width changes); 0 returns to the automatic
// choice. Throws scanrast::error for a width that is not 16, 8, 4 or 1, not
// compiled into this program or not run by this CPU.
inline void set_simd_width(int width) {
    fast::chosen_kernels().store(width == 0 ? nullptr : &fast::kernels_for(width), std::memory_order_release);
}

}  // namespace scanrast
// The program that draws clip-space input where the built-in rasterizer
// does not (blending, masks, other formats, views), compiled per pass.
// Every translation unit compiles these, so there are as few as can be:
// flat shading is Options', not a program of its own.
#define SCANRAST_PROGRAM ClipColour
#define SCANRAST_PROGRAM_FILE "../../programs/clip_colour.hpp"  // from fast/pass/program_user.hpp
#define SCANRAST_BUILTIN_PROGRAM_UNIFORMS scanrast::detail::ClipColourUniforms
#include "../program_passes.hpp"
// The built-in lighting as programs, for the targets and states its own
// rasterizers do not draw.
#define SCANRAST_PROGRAM Gouraud
#define SCANRAST_PROGRAM_FILE "../../programs/gouraud.hpp"
#define SCANRAST_BUILTIN_PROGRAM_UNIFORMS scanrast::detail::GouraudUniforms
#include "../program_passes.hpp"
#define SCANRAST_PROGRAM Phong
#define SCANRAST_PROGRAM_FILE "../../programs/phong.hpp"
#define SCANRAST_BUILTIN_PROGRAM_UNIFORMS scanrast::detail::PhongUniforms
#include "../program_passes.hpp"

#endif  // SCANRAST_CXX20
