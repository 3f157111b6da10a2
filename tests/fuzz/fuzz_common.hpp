#pragma once
// Shared by the fuzz targets (tests/fuzz/*.cpp): reading the fuzzer's bytes
// as numbers, framebuffers with a canary region, drawing clip-space
// triangles on both paths, and the checks every target makes.
//
// Every check that fails prints what it found and aborts, which libFuzzer
// (and the corpus replay) reports as a crash with the input that caused it.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <scanrast/scanrast.hpp>

namespace fuzz {

[[noreturn]] inline void fail(const char* what, const std::string& detail = "") {
    std::fprintf(stderr, "fuzz check failed: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
    std::fflush(stderr);
    std::abort();
}

inline void check(bool ok, const char* what, const std::string& detail = "") {
    if (!ok) fail(what, detail);
}

// The fuzzer's bytes as a stream of numbers; past the end every read gives 0.
class Input {
public:
    Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

    std::size_t left() const noexcept { return n_; }
    std::uint8_t byte() noexcept {
        if (n_ == 0) return 0;
        --n_;
        return *p_++;
    }
    std::uint16_t u16() noexcept { return std::uint16_t(byte() | (unsigned(byte()) << 8)); }
    std::uint32_t u32() noexcept { return std::uint32_t(u16()) | (std::uint32_t(u16()) << 16); }
    bool flag() noexcept { return (byte() & 1u) != 0; }
    // 0 .. n - 1 (n >= 1)
    int below(int n) noexcept { return n <= 256 ? int(byte()) % n : int(u32() % std::uint32_t(n)); }
    // Any float bit pattern: NaN, infinities, subnormals, -0.
    float raw() noexcept { return std::bit_cast<float>(u32()); }
    // A finite float of any magnitude (an infinity or NaN has a bit of its exponent cleared).
    float raw_finite() noexcept {
        std::uint32_t b = u32();
        if ((b & 0x7f800000u) == 0x7f800000u) b &= ~0x00800000u;
        return std::bit_cast<float>(b);
    }
    // A "nice" float: finite, in [lo, hi], on a grid of 65536 steps.
    float nice(float lo, float hi) noexcept { return lo + (hi - lo) * float(u16()) / 65535.0f; }
    // A finite float of magnitude 2^-20 .. 2^e_max, either sign, or 0.
    float scaled(int e_max) noexcept {
        const std::uint16_t m = u16();
        const int e = below(e_max + 21) - 20;
        const float v = std::ldexp(1.0f + float(m & 0x7fffu) / 32768.0f, e);
        return (m & 0x8000u) ? -v : v;
    }

private:
    const std::uint8_t* p_;
    std::size_t n_;
};

inline std::string str(const glm::vec4& v) {
    char b[160];
    std::snprintf(b, sizeof b, "(%.9g, %.9g, %.9g, %.9g)", double(v.x), double(v.y), double(v.z), double(v.w));
    return b;
}
inline std::string str(const glm::dvec4& v) {
    char b[200];
    std::snprintf(b, sizeof b, "(%.17g, %.17g, %.17g, %.17g)", v.x, v.y, v.z, v.w);
    return b;
}

// The clear values of every target: a colour and depth no draw produces by
// chance in the canary region.
inline constexpr glm::vec4 clear_colour{0.1f, 0.2f, 0.3f, 0.4f};
inline constexpr float clear_depth = 0.75f;

// A framebuffer and the viewport drawn into it. Pixels outside the scissor
// (the viewport within the framebuffer) are the canary: no draw may change them.
struct Target {
    int width = 8, height = 8;
    scanrast::Viewport viewport{0, 0, 8, 8};

    bool in_scissor(int x, int y) const noexcept {
        return x >= viewport.x && x < viewport.x + viewport.width && y >= viewport.y &&
               y < viewport.y + viewport.height && x >= 0 && y >= 0 && x < width && y < height;
    }
    long long scissor_area() const noexcept {
        const long long w = std::min(width, viewport.x + viewport.width) - std::max(0, viewport.x);
        const long long h = std::min(height, viewport.y + viewport.height) - std::max(0, viewport.y);
        return w > 0 && h > 0 ? w * h : 0;
    }
    scanrast::Framebuffer make() const {
        scanrast::Framebuffer fb(width, height);
        fb.clear(clear_colour, clear_depth);
        return fb;
    }
};

// A small framebuffer; the viewport usually leaves a border of canary
// pixels on every side, sometimes reaches past an edge.
inline Target read_target(Input& in) {
    Target t;
    const std::uint8_t shape = in.byte();
    t.width = 1 + in.below(20);
    t.height = 1 + in.below(20);
    if (shape & 1u) {  // a viewport of its own, anywhere near the framebuffer
        t.viewport = {in.below(13) - 4, in.below(13) - 4, 1 + in.below(24), 1 + in.below(24)};
    } else {  // a border of 2 pixels all round
        t.viewport = {2, 2, t.width, t.height};
        t.width += 4;
        t.height += 4;
    }
    return t;
}

// The canary is untouched; every depth is in [0, 1] (so none is NaN).
inline void check_framebuffer(const Target& t, const scanrast::Framebuffer& fb, const char* path) {
    const scanrast::Rgba8 clear = scanrast::to_rgba8(clear_colour);
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
            const float d = fb.depth(x, y);
            check(d >= 0.0f && d <= 1.0f, "depth outside [0, 1]", path);
            if (!t.in_scissor(x, y))
                check(fb.colour(x, y) == clear && d == clear_depth, "a pixel outside the viewport changed",
                      std::string(path) + " at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
        }
}

inline bool partition_holds(const scanrast::Stats& s) {
    return s.triangles_in == s.dropped_non_finite + s.outside + s.culled + s.degenerate + s.rasterized;
}

// The counts of one draw of `triangles` into `t`.
inline void check_stats(const scanrast::Stats& s, std::uint64_t triangles, const Target& t, const char* path) {
    check(s.triangles_in == triangles, "triangles_in", path);
    check(partition_holds(s), "the Stats partition", path);
    check(s.clipped <= s.triangles_in - s.dropped_non_finite, "clipped", path);
    check(s.fragments_passed <= s.fragments_shaded, "fragments_passed > fragments_shaded", path);
    // The pieces of one triangle do not overlap: at most the scissor's area each.
    check(s.fragments_shaded <= s.rasterized * std::uint64_t(t.scissor_area()), "more fragments than pixels", path);
}

inline std::string stats_string(const scanrast::Stats& s) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "in %llu dropped %llu outside %llu clipped %llu culled %llu degenerate %llu rasterized %llu shaded "
                  "%llu passed %llu",
                  (unsigned long long)s.triangles_in, (unsigned long long)s.dropped_non_finite,
                  (unsigned long long)s.outside, (unsigned long long)s.clipped, (unsigned long long)s.culled,
                  (unsigned long long)s.degenerate, (unsigned long long)s.rasterized,
                  (unsigned long long)s.fragments_shaded, (unsigned long long)s.fragments_passed);
    return b;
}

inline bool same_stats(const scanrast::Stats& a, const scanrast::Stats& b, bool compare_passed = true) {
    return a.triangles_in == b.triangles_in && a.dropped_non_finite == b.dropped_non_finite && a.outside == b.outside &&
           a.clipped == b.clipped && a.culled == b.culled && a.degenerate == b.degenerate &&
           a.rasterized == b.rasterized && a.fragments_shaded == b.fragments_shaded &&
           (!compare_passed || a.fragments_passed == b.fragments_passed);
}

// One path's result: its Stats and the framebuffer (canaries, depth range).
inline void check_drawn(const scanrast::Stats& s, std::uint64_t triangles, const Target& t,
                        const scanrast::Framebuffer& fb, const char* path) {
    check_stats(s, triangles, t, path);
    check_framebuffer(t, fb, path);
}

// The two paths counted alike (fragments passed only where compare_passed).
inline void check_same_stats(const scanrast::Stats& reference, const scanrast::Stats& fast,
                             bool compare_passed = true) {
    check(same_stats(reference, fast, compare_passed), "the paths' Stats differ",
          "reference " + stats_string(reference) + "; fast " + stats_string(fast));
}

// Every fragment the reference shades: inside the scissor, with finite
// values; counts fragments per pixel.
struct CheckingShader {
    const Target* target;
    std::vector<int>* count;  // per pixel, y * width + x
    glm::vec4 operator()(const scanrast::Fragment& f) const {
        check(target->in_scissor(f.x, f.y), "a fragment outside the viewport",
              "(" + std::to_string(f.x) + ", " + std::to_string(f.y) + ")");
        check(f.depth >= 0.0f && f.depth <= 1.0f, "fragment depth outside [0, 1]");
        for (double w : f.weights) check(std::isfinite(w), "a fragment weight is not finite");
        ++(*count)[std::size_t(f.y) * std::size_t(target->width) + std::size_t(f.x)];
        return f.colour;
    }
};

// The position-only mesh that draw() turns into exactly the clip-space
// vertices a, b, c: positions (1, 0, 0), (0, 1, 0), (0, 0, 1) under the
// projection matrix whose columns are the vertices (the vertex stage's
// exact products give them bit for bit). A vertex that is not finite
// cannot be a matrix column: it becomes a NaN position instead, which the
// vertex stage turns into a NaN clip position (dropped as the original is).
struct ClipMesh {
    scanrast::Mesh mesh;
    glm::mat4 projection{0.0f};
};

inline ClipMesh clip_mesh(const scanrast::ClipVertex& a, const scanrast::ClipVertex& b, const scanrast::ClipVertex& c) {
    ClipMesh m;
    const scanrast::ClipVertex* v[3] = {&a, &b, &c};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k < 3; ++k) {
        glm::vec3 p(0.0f);
        p[k] = 1.0f;
        if (scanrast::detail::all_finite(v[k]->position))
            m.projection[k] = v[k]->position;
        else
            p = glm::vec3(nan);
        m.mesh.positions.push_back(p);
        m.mesh.colours.push_back(glm::vec3(v[k]->colour));
    }
    m.mesh.indices = {0, 1, 2};
    return m;
}

// Draws a clip-space triangle list on the fast path: one queued draw per
// triangle (each its own ClipMesh), one flush. Unlit, colours from the vertices.
inline scanrast::Stats draw_fast(scanrast::Framebuffer& fb, std::span<const scanrast::ClipVertex> tris,
                                 const scanrast::Options& o, int threads = 1) {
    scanrast::Renderer r(threads);
    std::vector<ClipMesh> meshes;
    meshes.reserve(tris.size() / 3);
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) meshes.push_back(clip_mesh(tris[t], tris[t + 1], tris[t + 2]));
    for (const ClipMesh& m : meshes) {
        scanrast::Pipeline p;
        p.lighting = false;
        p.options = o;
        p.options.path = scanrast::Path::fast;
        p.options.threads = threads;
        p.projection = m.projection;
        r.draw(m.mesh, p);
    }
    return r.flush(fb);
}

inline scanrast::Options read_options(Input& in) {
    scanrast::Options o;
    const std::uint8_t b = in.byte();
    o.cull = std::array{scanrast::CullMode::none, scanrast::CullMode::back, scanrast::CullMode::front,
                        scanrast::CullMode::none}[b & 3u];
    o.front_face = (b & 4u) ? scanrast::FrontFace::cw : scanrast::FrontFace::ccw;
    o.interpolation = (b & 8u) ? scanrast::Interpolation::screen_linear : scanrast::Interpolation::perspective;
    o.depth_write = (b & 16u) == 0;
    o.depth_func = scanrast::DepthFunc(in.below(8));
    return o;
}

}  // namespace fuzz
