#pragma once
// Textures, reference side: Texture (RGBA8 or RGBA32F texels and the mip
// chain), Sampler (GL's filters, wrap modes and LOD clamps) and the sampling
// functions sample, sample_grad and texture_lod, one texel fetch at a time,
// as the OpenGL 4.5 spec states them (8.14 "Texture Minification", 8.15
// "Texture Magnification"; 3.8.11 in GL 2.1). They are the oracle of any
// faster sampler.
//
// Texel (i, j) of a level w x h is column i of row j; row 0 is the first row
// given (GL's first uploaded row, t = 0), so texel (i, j) has its centre at
// texture coordinates (s, t) = ((i + 0.5) / w, (j + 0.5) / h). A sample
// returns float RGBA: RGBA8 texels as byte / 255, sRGB texels decoded to
// linear first, RGBA32F texels as stored.
//
// The mip chain has GL's sizes: level k + 1 is max(1, floor(w_k / 2)) x
// max(1, floor(h_k / 2)), down to 1 x 1 (1 + floor(log2(max(w, h))) levels).
// Each axis of a level is filtered from the one above by a box:
//   size 1     the texel itself, weight 1
//   even n     texels 2i, 2i + 1 with weights (1/2, 1/2)
//   odd n > 1  texels 2i, 2i + 1, 2i + 2 with weights ((m - i) / n, m / n, (i + 1) / n), m = floor(n / 2):
//              destination texel i covers source texels [i n / m, (i + 1) n / m), 2 + 1/m of them, and each
//              source texel weighs what it overlaps (the exact box of the destination texel's footprint)
// The 2D weights are the products of the two axes'. Rounding of RGBA8 levels:
//   - both axes even or 1: in two steps, as ../shared/bench/SCENES.md ("Scene `textured`") states and
//     llvmpipe's glGenerateMipmap does, avg(avg(P00, P10), avg(P01, P11)) with avg(x, y) = (x + y + 1) >> 1
//     (an axis of size 1 takes its one texel twice);
//   - an odd axis: the exact weighted sum of the bytes (integer weights over n_x n_y), rounded once, half up;
//   - sRGB textures: R, G and B decoded to linear (the exact EOTF), the weighted mean taken in linear (in
//     double) and encoded back (the exact inverse), rounded to the nearest byte; alpha as a non-sRGB channel.
// RGBA32F levels are the weighted mean in double, stored as float.
//
// Bad input never reads out of bounds nor converts a float out of int range:
//   - a NaN texture coordinate is 0. The texel coordinate u = s x size (float) is what the wrap sees: an
//     infinite u (s infinite, or beyond float once multiplied) is 0 under repeat and mirrored_repeat (no
//     period to reduce it by), and under clamp_to_edge / clamp_to_border clamps as any large value does
//     (the edge texel, or the border colour). Finite u of any size is reduced in float (fmod, exact), so
//     repeat stays exact up to FLT_MAX.
//   - a NaN derivative component is 0; an infinite one (or a footprint beyond double) makes rho infinite,
//     so lambda is max_lod (the smallest level), and anisotropy is off for it.
//   - a NaN lod (sample) is 0 before the bias; +-inf clamps to max_lod / min_lod.
//   - a Sampler that validate() would refuse samples as well: a NaN lod_bias is 0, a NaN min_lod / max_lod
//     the GL default, min_lod > max_lod gives max_lod, max_anisotropy is clamped to [1, 16] (NaN as 1),
//     a mag_filter other than linear is nearest, an unknown wrap is clamp_to_edge, an unknown min_filter
//     nearest.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "error.hpp"
#include "framebuffer.hpp"

namespace scanrast {

enum class TextureFormat { rgba8, rgba32f };

inline std::string texture_format_name(TextureFormat f) {
    switch (f) {
        case TextureFormat::rgba8: return "rgba8";
        case TextureFormat::rgba32f: return "rgba32f";
    }
    return "unknown (" + std::to_string(int(f)) + ")";
}

// The sRGB transfer functions of IEC 61966-2-1 (as GL's sRGB textures
// decode, spec 8.24), on values in [0, 1].
inline double srgb_to_linear(double c) noexcept {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
inline double linear_to_srgb(double l) noexcept {
    return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}
// A linear value to the nearest sRGB byte (clamped to [0, 1], NaN as 0).
inline std::uint8_t linear_to_srgb8(double l) noexcept {
    const double c = l > 0.0 ? (l < 1.0 ? l : 1.0) : 0.0;
    return static_cast<std::uint8_t>(std::nearbyint(linear_to_srgb(c) * 255.0));
}
// Each byte decoded, as a fetch from an sRGB texture returns it (float of the
// double EOTF: 0 -> 0, 255 -> 1, 188 -> 0.5029).
inline const std::array<float, 256>& srgb_decode_table() noexcept {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (std::size_t b = 0; b < t.size(); ++b) t[b] = static_cast<float>(srgb_to_linear(double(b) / 255.0));
        return t;
    }();
    return table;
}

// How a texture is made: `srgb` says its RGBA8 colour channels are sRGB
// encoded (decoded to linear before filtering; alpha is linear), `mipmaps`
// builds the mip chain at construction (without it the texture has level 0
// only until generate_mipmaps(), and every mipmap filter reads level 0, as GL
// with GL_TEXTURE_MAX_LEVEL 0).
struct TextureOptions {
    bool srgb = false;
    bool mipmaps = true;
};

// The number of levels of a w x h mip chain: 1 + floor(log2(max(w, h))).
inline int mip_level_count(int width, int height) noexcept {
    int n = 1;
    for (int size = std::max(width, height); size > 1; size /= 2) ++n;
    return n;
}

namespace detail {
struct TextureLevel {
    int width = 0, height = 0;
    // An rgba8 texture's texels, rows from t = 0, are at `offset` in the
    // texture's one array of every level (which the fast path gathers from
    // with one index per lane, whatever level each lane reads).
    std::size_t offset = 0;
    std::vector<glm::vec4> rgba32f;  // an rgba32f texture's
};

// Each level's size and place in the texture's array as int32 (at most 15
// levels, 16384^2 x 4/3 texels in all): the tables the fast path gathers
// from when the lanes of a vector read different levels.
struct LevelGeometry {
    std::array<std::int32_t, 16> width{}, height{}, offset{};
    bool power_of_two = false;  // level 0's width and height (so every level's)
    bool opaque = false;        // rgba8 with every alpha 255 (so every level's)
};

// The source texels one destination texel of a level weighs along one axis
// of source size n (the box of the file comment): `count` texels from
// `first`, weights weight[k] / denominator.
struct BoxTaps {
    int first = 0, count = 1;
    std::array<int, 3> weight{1, 0, 0};
    int denominator = 1;
};
inline BoxTaps box_taps(int n, int i) noexcept {
    if (n == 1) return {0, 1, {1, 0, 0}, 1};
    if (n % 2 == 0) return {2 * i, 2, {1, 1, 0}, 2};
    const int m = n / 2;
    return {2 * i, 3, {m - i, m, i + 1}, n};
}

inline int byte_channel(const Rgba8& p, int c) noexcept {
    switch (c) {
        case 0: return p.r;
        case 1: return p.g;
        case 2: return p.b;
        default: return p.a;
    }
}

// Level k + 1 from level k.
// The level after `src`; rgba8 texels are read from src8 and written to dst8
// (the next level's place in the texture's array, sized by the caller).
inline TextureLevel next_mip_level(const TextureLevel& src, const Rgba8* src8, TextureFormat format, bool srgb,
                                   Rgba8* dst8) {
    TextureLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    const std::size_t count = std::size_t(dst.width) * std::size_t(dst.height);
    const auto at = [&](int i, int j) { return std::size_t(j) * std::size_t(src.width) + std::size_t(i); };
    std::array<double, 256> decoded{};
    if (srgb)
        for (std::size_t b = 0; b < decoded.size(); ++b) decoded[b] = srgb_to_linear(double(b) / 255.0);
    if (format == TextureFormat::rgba32f) dst.rgba32f.resize(count);
    for (int j = 0; j < dst.height; ++j) {
        const BoxTaps ty = box_taps(src.height, j);
        for (int i = 0; i < dst.width; ++i) {
            const BoxTaps tx = box_taps(src.width, i);
            const std::size_t out = std::size_t(j) * std::size_t(dst.width) + std::size_t(i);
            const std::int64_t denominator = std::int64_t(tx.denominator) * ty.denominator;
            if (format == TextureFormat::rgba32f) {
                glm::dvec4 sum(0.0);
                for (int b = 0; b < ty.count; ++b)
                    for (int a = 0; a < tx.count; ++a)
                        sum += double(tx.weight[std::size_t(a)] * ty.weight[std::size_t(b)]) *
                               glm::dvec4(src.rgba32f[at(tx.first + a, ty.first + b)]);
                dst.rgba32f[out] = glm::vec4(sum / double(denominator));
                continue;
            }
            // Both axes even or 1: SCENES.md's two-step rounding (an axis of size 1 takes its texel twice).
            const bool two_step = tx.denominator <= 2 && ty.denominator <= 2;
            const int i1 = tx.first + tx.count - 1, j1 = ty.first + ty.count - 1;
            std::array<std::uint8_t, 4> result{};
            for (int c = 0; c < 4; ++c) {
                if (srgb && c < 3) {
                    double sum = 0.0;
                    for (int b = 0; b < ty.count; ++b)
                        for (int a = 0; a < tx.count; ++a)
                            sum += double(tx.weight[std::size_t(a)] * ty.weight[std::size_t(b)]) *
                                   decoded[std::size_t(byte_channel(src8[at(tx.first + a, ty.first + b)], c))];
                    result[std::size_t(c)] = linear_to_srgb8(sum / double(denominator));
                } else if (two_step) {
                    const auto avg = [](int x, int y) { return (x + y + 1) >> 1; };
                    const int p00 = byte_channel(src8[at(tx.first, ty.first)], c);
                    const int p10 = byte_channel(src8[at(i1, ty.first)], c);
                    const int p01 = byte_channel(src8[at(tx.first, j1)], c);
                    const int p11 = byte_channel(src8[at(i1, j1)], c);
                    result[std::size_t(c)] = static_cast<std::uint8_t>(avg(avg(p00, p10), avg(p01, p11)));
                } else {
                    std::int64_t sum = 0;  // at most 255 x 16383^2: no overflow
                    for (int b = 0; b < ty.count; ++b)
                        for (int a = 0; a < tx.count; ++a)
                            sum += std::int64_t(tx.weight[std::size_t(a)]) * ty.weight[std::size_t(b)] *
                                   byte_channel(src8[at(tx.first + a, ty.first + b)], c);
                    result[std::size_t(c)] = static_cast<std::uint8_t>((2 * sum + denominator) / (2 * denominator));
                }
            }
            dst8[out] = {result[0], result[1], result[2], result[3]};
        }
    }
    return dst;
}
}  // namespace detail

// A 2D texture: RGBA8 or RGBA32F texels, w x h from 1 x 1 to
// max_framebuffer_size squared, rows from t = 0, and its mip chain.
class Texture {
public:
    // Throws scanrast::error for a size outside 1 .. max_framebuffer_size or
    // a texel count other than width x height, naming which.
    Texture(int width, int height, std::span<const Rgba8> texels, TextureOptions options = {})
        : format_(TextureFormat::rgba8), srgb_(options.srgb) {
        check_texels(width, height, texels.size());
        rgba8_.assign(texels.begin(), texels.end());
        levels_.push_back({width, height, 0, {}});
        if (options.mipmaps) generate_mipmaps();
        index_levels();
    }
    // Float texels, stored as they are (HDR values and NaN too). sRGB is for
    // 8-bit texels only: options.srgb throws.
    Texture(int width, int height, std::span<const glm::vec4> texels, TextureOptions options = {})
        : format_(TextureFormat::rgba32f), srgb_(false) {
        if (options.srgb) throw error("texture: sRGB decoding is for rgba8 texels, not rgba32f");
        check_texels(width, height, texels.size());
        levels_.push_back({width, height, 0, std::vector<glm::vec4>(texels.begin(), texels.end())});
        if (options.mipmaps) generate_mipmaps();
        index_levels();
    }

    // Builds levels 1 .. mip_level_count - 1 from level 0, once: a texture
    // that has them is left as it is.
    void generate_mipmaps() {
        const int n = mip_level_count(width(), height());
        if (levels() == n) return;
        levels_.reserve(std::size_t(n));
        // Every level's place first: the array does not move while levels are written into it.
        std::vector<std::size_t> offsets{0};
        for (int w = width(), h = height(), k = 1; k <= n; ++k, w = std::max(1, w / 2), h = std::max(1, h / 2))
            offsets.push_back(offsets.back() + std::size_t(w) * std::size_t(h));
        if (format_ == TextureFormat::rgba8) rgba8_.resize(offsets.back());
        while (int(levels_.size()) < n) {
            const std::size_t k = levels_.size();
            Rgba8* const base = rgba8_.data();  // null for rgba32f textures, which do not read it
            levels_.push_back(detail::next_mip_level(levels_.back(), base ? base + offsets[k - 1] : nullptr, format_,
                                                     srgb_, base ? base + offsets[k] : nullptr));
            levels_.back().offset = offsets[k];
        }
        index_levels();
    }

    // Replaces the texels of one level (GL's glTexImage2D at that level,
    // with the chain's size), for chains not filtered from level 0: a
    // texture whose levels are flat distinct colours shows which level a
    // pixel reads. Builds the chain first where it is not there. Throws
    // scanrast::error for a level outside the chain, a texel count other
    // than the level's width x height, or texels of the other format.
    void set_level(int level, std::span<const Rgba8> texels) {
        const detail::TextureLevel& l = level_to_set(level, TextureFormat::rgba8, texels.size());
        std::copy(texels.begin(), texels.end(), rgba8_.begin() + std::ptrdiff_t(l.offset));
        index_levels();
    }
    void set_level(int level, std::span<const glm::vec4> texels) {
        detail::TextureLevel& l = level_to_set(level, TextureFormat::rgba32f, texels.size());
        l.rgba32f.assign(texels.begin(), texels.end());
        index_levels();
    }

    TextureFormat format() const noexcept { return format_; }
    bool srgb() const noexcept { return srgb_; }
    // The levels there are: 1 without the chain, mip_level_count with it.
    int levels() const noexcept { return int(levels_.size()); }
    bool has_mipmaps() const noexcept { return levels() == mip_level_count(width(), height()); }
    // A level's size (a level beyond the last is the last).
    int width(int level = 0) const noexcept { return level_at(level).width; }
    int height(int level = 0) const noexcept { return level_at(level).height; }

    // A level's texels as stored, rows from t = 0 (empty for the other format).
    std::span<const Rgba8> texels_rgba8(int level = 0) const noexcept {
        if (format_ != TextureFormat::rgba8) return {};
        const detail::TextureLevel& l = level_at(level);
        return std::span<const Rgba8>(rgba8_).subspan(l.offset, std::size_t(l.width) * std::size_t(l.height));
    }
    // Every level's rgba8 texels in one array, level k's at level_at(k).offset.
    const Rgba8* rgba8_levels() const noexcept { return rgba8_.data(); }
    const detail::LevelGeometry& level_geometry() const noexcept { return geometry_; }
    std::span<const glm::vec4> texels_rgba32f(int level = 0) const noexcept { return level_at(level).rgba32f; }

    // Texel (i, j) of a level as a sample reads it: float RGBA, bytes / 255,
    // sRGB decoded. The level and i, j are clamped to what there is.
    glm::vec4 texel(int level, int i, int j) const noexcept {
        const detail::TextureLevel& l = level_at(level);
        return fetch(l, std::clamp(i, 0, l.width - 1), std::clamp(j, 0, l.height - 1));
    }

    // No bounds check: what the samplers call with wrapped indices.
    glm::vec4 fetch(const detail::TextureLevel& l, int i, int j) const noexcept {
        const std::size_t k = std::size_t(j) * std::size_t(l.width) + std::size_t(i);
        if (format_ == TextureFormat::rgba32f) return l.rgba32f[k];
        const Rgba8 p = rgba8_[l.offset + k];
        if (!srgb_) return load_colour(p);
        const std::array<float, 256>& decode = srgb_decode_table();
        return {decode[p.r], decode[p.g], decode[p.b], float(p.a) / 255.0f};
    }
    const detail::TextureLevel& level_at(int level) const noexcept {
        return levels_[std::size_t(std::clamp(level, 0, levels() - 1))];
    }

private:
    void index_levels() noexcept {
        for (std::size_t k = 0; k < levels_.size(); ++k) {
            geometry_.width[k] = levels_[k].width;
            geometry_.height[k] = levels_[k].height;
            geometry_.offset[k] = std::int32_t(levels_[k].offset);
        }
        const auto pow2 = [](int n) { return (n & (n - 1)) == 0; };
        geometry_.power_of_two = pow2(width()) && pow2(height());
        geometry_.opaque = format_ == TextureFormat::rgba8 &&
                           std::all_of(rgba8_.begin(), rgba8_.end(), [](const Rgba8& p) { return p.a == 255; });
    }
    detail::TextureLevel& level_to_set(int level, TextureFormat format, std::size_t count) {
        if (format != format_)
            throw error("texture set_level: " + texture_format_name(format) + " texels for an " +
                        texture_format_name(format_) + " texture");
        generate_mipmaps();
        if (level < 0 || level >= levels())
            throw error("texture set_level: level " + std::to_string(level) + " is outside 0 .. " +
                        std::to_string(levels() - 1));
        detail::TextureLevel& l = levels_[std::size_t(level)];
        const std::size_t needed = std::size_t(l.width) * std::size_t(l.height);
        if (count != needed)
            throw error("texture set_level: level " + std::to_string(level) + " texel count " + std::to_string(count) +
                        " does not match its size " + std::to_string(l.width) + "x" + std::to_string(l.height) + " (" +
                        std::to_string(needed) + " texels)");
        return l;
    }

    static void check_texels(int width, int height, std::size_t count) {
        validate_size(width, height, "texture");
        const std::size_t needed = std::size_t(width) * std::size_t(height);
        if (count != needed)
            throw error("texture texel count " + std::to_string(count) + " does not match its size " +
                        std::to_string(width) + "x" + std::to_string(height) + " (" + std::to_string(needed) +
                        " texels)");
    }

    TextureFormat format_;
    bool srgb_;
    std::vector<detail::TextureLevel> levels_;
    std::vector<Rgba8> rgba8_;  // an rgba8 texture's levels, one after the other
    detail::LevelGeometry geometry_;
};

// GL's texture filters (glTexParameter GL_TEXTURE_MIN_FILTER / MAG_FILTER);
// magnification takes nearest and linear only.
enum class Filter {
    nearest,
    linear,
    nearest_mipmap_nearest,
    linear_mipmap_nearest,
    nearest_mipmap_linear,
    linear_mipmap_linear
};
// GL's wrap modes (GL_TEXTURE_WRAP_S / _T).
enum class Wrap { repeat, clamp_to_edge, mirrored_repeat, clamp_to_border };

inline std::string filter_name(Filter f) {
    switch (f) {
        case Filter::nearest: return "nearest";
        case Filter::linear: return "linear";
        case Filter::nearest_mipmap_nearest: return "nearest_mipmap_nearest";
        case Filter::linear_mipmap_nearest: return "linear_mipmap_nearest";
        case Filter::nearest_mipmap_linear: return "nearest_mipmap_linear";
        case Filter::linear_mipmap_linear: return "linear_mipmap_linear";
    }
    return "unknown (" + std::to_string(int(f)) + ")";
}
inline std::string wrap_name(Wrap w) {
    switch (w) {
        case Wrap::repeat: return "repeat";
        case Wrap::clamp_to_edge: return "clamp_to_edge";
        case Wrap::mirrored_repeat: return "mirrored_repeat";
        case Wrap::clamp_to_border: return "clamp_to_border";
    }
    return "unknown (" + std::to_string(int(w)) + ")";
}

// GL_MAX_TEXTURE_LOD_BIAS (llvmpipe's): the sampler's bias is clamped to +-16.
inline constexpr float max_texture_lod_bias = 16.0f;
// GL_MAX_TEXTURE_MAX_ANISOTROPY.
inline constexpr float max_texture_anisotropy = 16.0f;

// How a texture is sampled; every default is GL's (min filter
// nearest_mipmap_linear, mag linear, repeat, border (0, 0, 0, 0), LOD range
// [-1000, 1000], anisotropy 1 = off).
struct Sampler {
    Filter min_filter = Filter::nearest_mipmap_linear;
    Filter mag_filter = Filter::linear;
    Wrap wrap_s = Wrap::repeat;  // along s (u, the texture's width)
    Wrap wrap_t = Wrap::repeat;  // along t (v, its height)
    // What clamp_to_border reads outside the texture: clamped to [0, 1] on
    // rgba8 textures (GL clamps it for unorm formats), taken as linear on sRGB
    // ones (not decoded), as it is on rgba32f.
    glm::vec4 border_colour{0.0f};
    float lod_bias = 0.0f;  // added to lambda, after clamping to +-max_texture_lod_bias
    float min_lod = -1000.0f, max_lod = 1000.0f;
    float max_anisotropy = 1.0f;  // 1 .. 16; the samples along the footprint are at most floor of it
};

// Throws scanrast::error, naming the field, for a sampler GL would refuse: a
// mag filter with mipmaps, an unknown enum value, a NaN LOD value, min_lod >
// max_lod, max_anisotropy outside [1, 16]. The samplers take any sampler
// anyway (the file comment says how).
inline void validate(const Sampler& s) {
    const auto filter_ok = [](Filter f) { return int(f) >= 0 && int(f) <= int(Filter::linear_mipmap_linear); };
    if (!filter_ok(s.min_filter)) throw error("sampler min_filter " + filter_name(s.min_filter) + " is not a filter");
    if (s.mag_filter != Filter::nearest && s.mag_filter != Filter::linear)
        throw error("sampler mag_filter " + filter_name(s.mag_filter) + " is not nearest or linear");
    for (const Wrap w : {s.wrap_s, s.wrap_t})
        if (int(w) < 0 || int(w) > int(Wrap::clamp_to_border))
            throw error("sampler wrap " + wrap_name(w) + " is not a wrap mode");
    if (s.lod_bias != s.lod_bias) throw error("sampler lod_bias is NaN");
    if (s.min_lod != s.min_lod || s.max_lod != s.max_lod) throw error("sampler min_lod or max_lod is NaN");
    if (s.min_lod > s.max_lod)
        throw error("sampler min_lod " + std::to_string(s.min_lod) + " is above max_lod " + std::to_string(s.max_lod));
    if (!(s.max_anisotropy >= 1.0f && s.max_anisotropy <= max_texture_anisotropy))
        throw error("sampler max_anisotropy " + std::to_string(s.max_anisotropy) + " is outside 1 .. 16");
}

namespace detail {
inline bool texel_linear(Filter f) noexcept {
    return f == Filter::linear || f == Filter::linear_mipmap_nearest || f == Filter::linear_mipmap_linear;
}

// The texel coordinate u = s x size made safe to floor and convert (the file
// comment: NaN as 0, infinite as 0 under repeat and mirrored_repeat, clamped
// to [-1, size + 1] under the clamp modes, which selects the same texels).
inline float safe_texel_coordinate(float u, Wrap wrap, int size) noexcept {
    if (u != u) return 0.0f;
    if (wrap == Wrap::repeat || wrap == Wrap::mirrored_repeat) return std::isinf(u) ? 0.0f : u;
    return std::clamp(u, -1.0f, float(size) + 1.0f);
}

// GL's fmod(a, b) = a - b floor(a / b), in [0, b), for integer-valued a (exact in float).
inline float positive_fmod(float a, float b) noexcept {
    const float r = std::fmod(a, b);
    return r < 0.0f ? r + b : r;
}

// GL 4.5 table 8.20: the texel index along an axis of `size` texels for the
// integer-valued, finite coordinate c (floor(u) or floor(u - 1/2) (+ 1)).
// clamp_to_border gives -1 or size outside: the border.
inline int wrap_texel(Wrap wrap, float c, int size) noexcept {
    switch (wrap) {
        case Wrap::repeat: return int(positive_fmod(c, float(size)));
        case Wrap::mirrored_repeat: {  // (size - 1) - mirror(fmod(c, 2 size) - size)
            const int a = int(positive_fmod(c, 2.0f * float(size))) - size;
            return size - 1 - (a >= 0 ? a : -(1 + a));
        }
        case Wrap::clamp_to_border: return int(std::clamp(c, -1.0f, float(size)));
        case Wrap::clamp_to_edge: break;
    }
    return int(std::clamp(c, 0.0f, float(size - 1)));
}

inline glm::vec4 border_of(const Texture& tex, const Sampler& s) noexcept {
    return tex.format() == TextureFormat::rgba8 ? saturate(s.border_colour) : s.border_colour;
}

// Texel (i, j) of a level, or the border colour outside it (clamp_to_border).
inline glm::vec4 texel_or_border(const Texture& tex, const TextureLevel& l, const Sampler& s, int i, int j) noexcept {
    if (i < 0 || j < 0 || i >= l.width || j >= l.height) return border_of(tex, s);
    return tex.fetch(l, i, j);
}

// One level filtered at (s, t): nearest, i = wrap(floor(u)); or linear,
// i0 = wrap(floor(u - 1/2)), i1 = wrap(floor(u - 1/2) + 1), alpha = frac(u - 1/2)
// (and j, beta from v), blended in float with GL's weights (eq. 8.9).
inline glm::vec4 filter_level(const Texture& tex, int level, const Sampler& s, glm::vec2 st, bool linear) noexcept {
    const TextureLevel& l = tex.level_at(level);
    const float u = safe_texel_coordinate(st.x * float(l.width), s.wrap_s, l.width);
    const float v = safe_texel_coordinate(st.y * float(l.height), s.wrap_t, l.height);
    if (!linear)
        return texel_or_border(tex, l, s, wrap_texel(s.wrap_s, std::floor(u), l.width),
                               wrap_texel(s.wrap_t, std::floor(v), l.height));
    const float x = u - 0.5f, y = v - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float alpha = x - fx, beta = y - fy;
    const int i0 = wrap_texel(s.wrap_s, fx, l.width), i1 = wrap_texel(s.wrap_s, fx + 1.0f, l.width);
    const int j0 = wrap_texel(s.wrap_t, fy, l.height), j1 = wrap_texel(s.wrap_t, fy + 1.0f, l.height);
    return (1.0f - alpha) * (1.0f - beta) * texel_or_border(tex, l, s, i0, j0) +
           alpha * (1.0f - beta) * texel_or_border(tex, l, s, i1, j0) +
           (1.0f - alpha) * beta * texel_or_border(tex, l, s, i0, j1) +
           alpha * beta * texel_or_border(tex, l, s, i1, j1);
}

// lambda = clamp(lambda_base + clamp(bias, +-max bias), min_lod, max_lod)
// (GL eq. 8.6-8.7), for any sampler (the file comment).
inline float clamp_lod(float lambda_base, const Sampler& s) noexcept {
    if (lambda_base != lambda_base) lambda_base = 0.0f;
    const float bias =
        s.lod_bias == s.lod_bias ? std::clamp(s.lod_bias, -max_texture_lod_bias, max_texture_lod_bias) : 0.0f;
    const float lo = s.min_lod == s.min_lod ? s.min_lod : -1000.0f;
    const float hi = s.max_lod == s.max_lod ? s.max_lod : 1000.0f;
    float lambda = lambda_base + bias;
    lambda = lambda > lo ? lambda : lo;
    return lambda < hi ? lambda : hi;  // min_lod > max_lod: max_lod
}

// The filtered texel at (s, t) for the level of detail lambda (already
// biased and clamped): magnified for lambda <= c = 0, else GL's level
// selection for the min filter (8.14.3) over levels 0 .. q = levels - 1.
inline glm::vec4 sample_at_lod(const Texture& tex, const Sampler& s, glm::vec2 st, float lambda) noexcept {
    if (lambda <= 0.0f) return filter_level(tex, 0, s, st, s.mag_filter == Filter::linear);
    const int q = tex.levels() - 1;
    switch (s.min_filter) {
        case Filter::nearest: return filter_level(tex, 0, s, st, false);
        case Filter::linear: return filter_level(tex, 0, s, st, true);
        case Filter::nearest_mipmap_nearest:
        case Filter::linear_mipmap_nearest: {
            // d = ceil(lambda + 1/2) - 1, level 0 up to 1/2, q beyond q + 1/2
            const int d = lambda <= 0.5f ? 0 : lambda > float(q) + 0.5f ? q : int(std::ceil(lambda + 0.5f)) - 1;
            return filter_level(tex, std::min(d, q), s, st, texel_linear(s.min_filter));
        }
        case Filter::nearest_mipmap_linear:
        case Filter::linear_mipmap_linear: {
            const bool linear = texel_linear(s.min_filter);
            if (lambda >= float(q)) return filter_level(tex, q, s, st, linear);
            const int d1 = int(std::floor(lambda));
            const float f = lambda - float(d1);  // frac(lambda)
            return (1.0f - f) * filter_level(tex, d1, s, st, linear) + f * filter_level(tex, d1 + 1, s, st, linear);
        }
    }
    return filter_level(tex, 0, s, st, false);
}

inline glm::vec2 zero_nan(glm::vec2 d) noexcept { return {d.x == d.x ? d.x : 0.0f, d.y == d.y ? d.y : 0.0f}; }

// A pixel's footprint in level 0's texels: the lengths of its two axes
// (du/dx, dv/dx) and (du/dy, dv/dy), in double (no overflow for any float
// derivative), and what sample_grad does with them.
struct Footprint {
    float lambda = 0.0f;   // biased and clamped
    int samples = 1;       // along `axis`
    glm::vec2 axis{0.0f};  // the major axis in (s, t): the derivative it comes from
};
inline Footprint footprint(const Texture& tex, const Sampler& s, glm::vec2 duv_dx, glm::vec2 duv_dy) noexcept {
    duv_dx = zero_nan(duv_dx);
    duv_dy = zero_nan(duv_dy);
    const double w = tex.width(), h = tex.height();
    const double px = std::hypot(w * double(duv_dx.x), h * double(duv_dx.y));
    const double py = std::hypot(w * double(duv_dy.x), h * double(duv_dy.y));
    const double rho = std::max(px, py);  // GL's rho
    const float aniso = s.max_anisotropy == s.max_anisotropy
                            ? std::clamp(std::floor(s.max_anisotropy), 1.0f, max_texture_anisotropy)
                            : 1.0f;
    Footprint f;
    if (aniso <= 1.0f || !std::isfinite(rho) || rho == 0.0) {
        f.lambda = clamp_lod(static_cast<float>(std::log2(rho)), s);  // rho = 0: -inf, clamped
        return f;
    }
    // EXT_texture_filter_anisotropic: N = min(ceil(Pmax / Pmin), max), lambda = log2(Pmax / N).
    const double minor = std::min(px, py);
    const double ratio = minor > 0.0 ? std::ceil(rho / minor) : double(aniso);
    f.samples = int(std::min(ratio, double(aniso)));
    f.axis = px >= py ? duv_dx : duv_dy;
    f.lambda = clamp_lod(static_cast<float>(std::log2(rho / f.samples)), s);
    return f;
}
}  // namespace detail

// GLSL textureLod: the texture at (s, t) = uv for the level of detail `lod`
// (lambda_base; the sampler's bias and LOD clamps apply, as in GL).
inline glm::vec4 sample(const Texture& tex, const Sampler& s, glm::vec2 uv, float lod) noexcept {
    return detail::sample_at_lod(tex, s, uv, detail::clamp_lod(lod, s));
}

// The lambda sample_grad uses for the derivatives of (s, t) in window x and
// y: log2(rho) + bias clamped to [min_lod, max_lod], rho = max(|(du/dx,
// dv/dx)|, |(du/dy, dv/dy)|) with du/dx = width x ds/dx, dv/dx = height x
// dt/dx (level 0's size); with anisotropy, log2(rho / N) (sample_grad).
inline float texture_lod(const Texture& tex, const Sampler& s, glm::vec2 duv_dx, glm::vec2 duv_dy) noexcept {
    return detail::footprint(tex, s, duv_dx, duv_dy).lambda;
}

// GLSL textureGrad. With max_anisotropy > 1 the footprint's major axis P
// (the longer of the two derivative vectors, in texels Pmax, the other Pmin)
// is sampled N = min(ceil(Pmax / Pmin), floor(max_anisotropy)) times
// (EXT_texture_filter_anisotropic), at uv + P_uv ((k + 1/2) / N - 1/2) for k
// = 0 .. N - 1 (evenly over the pixel's extent along it), each with lambda =
// log2(Pmax / N), and the samples averaged. N = 1 (isotropic, lambda =
// log2(rho)) when anisotropy is off, rho is 0 or rho is infinite.
inline glm::vec4 sample_grad(const Texture& tex, const Sampler& s, glm::vec2 uv, glm::vec2 duv_dx,
                             glm::vec2 duv_dy) noexcept {
    const detail::Footprint f = detail::footprint(tex, s, duv_dx, duv_dy);
    if (f.samples == 1) return detail::sample_at_lod(tex, s, uv, f.lambda);
    glm::vec4 sum(0.0f);
    const float n = float(f.samples);
    for (int k = 0; k < f.samples; ++k)
        sum += detail::sample_at_lod(tex, s, uv + f.axis * ((float(k) + 0.5f) / n - 0.5f), f.lambda);
    return sum / n;
}

// The uniforms of the ready-made unlit textured program
// (scanrast/programs/textured.hpp): the model-view-projection matrix, the
// texture (it must outlive the draw) and its sampler, and a factor on the
// mesh's texture coordinates.
struct TexturedUniforms {
    glm::mat4 mvp{1.0f};
    const Texture* texture = nullptr;
    Sampler sampler{};
    float scale = 1.0f;
};

}  // namespace scanrast
#endif  // SCANRAST_CXX20
