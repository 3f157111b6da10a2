// The run-time choice of the fast path's SIMD width (fast/dispatch.hpp):
// which widths a program has and the CPU runs, the first choice (the
// widest, or SCANRAST_SIMD_WIDTH from the environment), set_simd_width and
// Renderer(threads, width) with their errors, and every width drawing the
// same coverage.

#include <doctest/doctest.h>

#include "support/check.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <scanrast/scanrast.hpp>

namespace {

namespace fast = scanrast::fast;
using test_support::error_message;

// Resets the process's choice when a test that changed it ends, however it ends.
struct AutomaticWidthAfter {
    ~AutomaticWidthAfter() { scanrast::set_simd_width(0); }
};

}  // namespace

TEST_CASE("dispatch: the widths this build runs, widest first, scalar and SSE2 among them") {
    const std::vector<int> widths = scanrast::available_simd_widths();
    REQUIRE(!widths.empty());
    for (std::size_t i = 1; i < widths.size(); ++i) CHECK(widths[i] < widths[i - 1]);
    // scanrast's own targets are built with SCANRAST_DISPATCH_SCALAR, on x86-64 (SSE2 its baseline).
    CHECK(widths.back() == 1);
#if defined(__x86_64__)
    CHECK(std::find(widths.begin(), widths.end(), 4) != widths.end());
    CHECK((std::find(widths.begin(), widths.end(), 8) != widths.end()) == fast::cpu_runs(8));
    CHECK((std::find(widths.begin(), widths.end(), 16) != widths.end()) == fast::cpu_runs(16));
#endif
    for (const int w : widths) {
        CAPTURE(w);
        const fast::Kernels& k = fast::kernels_for(w);
        CHECK(k.width == w);
        CHECK(std::string(k.name) == (w == 16 ? "avx512" : w == 8 ? "avx2" : w == 4 ? "sse2" : "scalar"));
    }
}

TEST_CASE("dispatch: the first choice is the widest, unless SCANRAST_SIMD_WIDTH asks for another") {
    const char* env = std::getenv("SCANRAST_SIMD_WIDTH");
    const int expected = env && *env ? std::atoi(env) : scanrast::available_simd_widths().front();
    CAPTURE(env ? env : "(unset)");
    CHECK(scanrast::simd_width() == expected);
    CHECK(scanrast::Renderer(1).simd_width() == expected);
}

TEST_CASE("dispatch: set_simd_width chooses for the Renderers made after it, draw() included") {
    const AutomaticWidthAfter reset;
    const int automatic = scanrast::simd_width();
    for (const int w : scanrast::available_simd_widths()) {
        CAPTURE(w);
        scanrast::set_simd_width(w);
        CHECK(scanrast::simd_width() == w);
        CHECK(std::string(scanrast::simd_name()) == fast::kernels_for(w).name);
        CHECK(scanrast::Renderer(2).simd_width() == w);
        // draw()'s cached Renderer is made again for the new width.
        scanrast::Framebuffer fb(32, 32);
        scanrast::Pipeline p;
        scanrast::draw(fb, scanrast::uv_sphere(4, 8), p);
        CHECK(fast::thread_renderer(1).simd_width() == w);
    }
    scanrast::set_simd_width(0);
    CHECK(scanrast::simd_width() == automatic);
}

TEST_CASE("dispatch: a width that is not one, not compiled in or not run by this CPU is refused, by name") {
    const AutomaticWidthAfter reset;
    const int before = scanrast::simd_width();
    for (const int w : {7, -1, 2, 32}) {
        CAPTURE(w);
        const std::string e = error_message([&] { scanrast::set_simd_width(w); });
        CHECK(e.find("SIMD width " + std::to_string(w) + " is not 16, 8, 4 or 1") != std::string::npos);
        CHECK_THROWS_AS(scanrast::Renderer(1, w), scanrast::error);
    }
    for (const int w : {16, 8}) {
        CAPTURE(w);
        if (fast::cpu_runs(w)) continue;
        const std::string e = error_message([&] { scanrast::set_simd_width(w); });
        CHECK(e.find(w == 16 ? "needs AVX-512 F, BW, DQ, VL and CD" : "needs AVX2, FMA, BMI1, BMI2 and POPCNT") !=
              std::string::npos);
        CHECK_THROWS_AS(scanrast::Renderer(1, w), scanrast::error);
    }
    CHECK(scanrast::simd_width() == before);  // a refused width changes nothing
}

TEST_CASE("dispatch: every width draws the reference's coverage, colours within 1/255 of each other") {
    const scanrast::Scene scene = scanrast::make_scene("sphere-8lights");
    std::vector<scanrast::Framebuffer> images;
    const std::vector<int> widths = scanrast::available_simd_widths();
    for (const int w : widths) {
        scanrast::Renderer r(1, w);
        images.emplace_back(256, 256);
        scanrast::Options o;
        o.threads = 1;
        scanrast::render(scene, images.back(), r, scanrast::LightingModel::opengl, o);
    }
    scanrast::Framebuffer ref(256, 256);
    scanrast::Options o;
    o.path = scanrast::Path::reference;
    scanrast::render(scene, ref, scanrast::LightingModel::opengl, o);
    for (std::size_t i = 0; i < widths.size(); ++i) {
        CAPTURE(widths[i]);
        int covered = 0, coverage_differs = 0, colour_differs = 0;
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x) {
                const bool a = images[i].depth(x, y) < 1.0f, b = ref.depth(x, y) < 1.0f;
                covered += b;
                coverage_differs += a != b;
                const scanrast::Rgba8 c = images[i].colour(x, y), d = images[0].colour(x, y);
                colour_differs += std::abs(c.r - d.r) > 1 || std::abs(c.g - d.g) > 1 || std::abs(c.b - d.b) > 1;
            }
        CHECK(covered > 10000);
        CHECK(coverage_differs == 0);
        CHECK(colour_differs == 0);
    }
}

#if defined(SCANRAST_TOOL)
TEST_CASE("dispatch: SCANRAST_SIMD_WIDTH in the environment, as the scanrast command sees it") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "scanrast_dispatch_test";
    fs::create_directories(dir);
    const fs::path err = dir / "stderr.txt";
    const auto run = [&](const std::string& env) {
        const std::string cmd =
            env + " \"" + SCANRAST_TOOL + "\" bench --scene sphere --frames 1 >/dev/null 2>\"" + err.string() + "\"";
        const int status = std::system(cmd.c_str());
        std::stringstream text;
        text << std::ifstream(err).rdbuf();
        return std::pair<int, std::string>{WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
    };
    for (const int w : scanrast::available_simd_widths()) {  // the command has the tests' passes
        CAPTURE(w);
        const auto r = run("SCANRAST_SIMD_WIDTH=" + std::to_string(w));
        CHECK(r.first == 0);
        CHECK(r.second.find(std::string("simd=") + fast::kernels_for(w).name + " width=" + std::to_string(w)) !=
              std::string::npos);
    }
    const auto bad = run("SCANRAST_SIMD_WIDTH=seven");
    CHECK(bad.first == 2);
    CHECK(bad.second.find("SCANRAST_SIMD_WIDTH=seven is not 16, 8, 4 or 1") != std::string::npos);
    if (!fast::cpu_runs(16)) {  // not compiled into the command, or compiled and refused
        const auto wide = run("SCANRAST_SIMD_WIDTH=16");
        CHECK(wide.first == 2);
        CHECK(wide.second.find("SCANRAST_SIMD_WIDTH=16: SIMD width 16 ") != std::string::npos);
    }
}
#endif
