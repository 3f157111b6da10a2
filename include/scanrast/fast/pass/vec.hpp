// Three float lanes as a vector, and the vector algebra of the lighting
// equations and of user programs over them, in one pass's lanes.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
namespace simd {
// floor and fract for |a| < 2^31 (texture coordinates, stripes).
inline F floor(F a) {
    const F r = to_float(round_to_int(a));
    return r - select(r > a, F::set1(1.0f), F::set1(0.0f));
}
inline F fract(F a) { return a - floor(a); }
inline F mix(F a, F b, F t) { return a + (b - a) * t; }
inline F abs(F a) { return max(a, F::set1(0.0f) - a); }
inline F operator-(F a) { return F::set1(0.0f) - a; }
}  // namespace simd

namespace lanes {
using simd::F;
using simd::M;

struct V3 {
    F x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(const V3& a, F s) { return {a.x * s, a.y * s, a.z * s}; }
inline F dot(const V3& a, const V3& b) { return simd::fmadd(a.x, b.x, simd::fmadd(a.y, b.y, a.z * b.z)); }
inline V3 splat(glm::vec3 v) { return {F::set1(v.x), F::set1(v.y), F::set1(v.z)}; }
using simd::abs;
// v / |v|, or 0 where v is 0 or not finite, as scanrast::unit_or_zero.
// Lengths far from 1 (where |v|^2 could over- or underflow) are scaled by
// the largest component first; the common case is one rsqrt.
inline V3 unit_or_zero(const V3& v) {
    const F len2 = dot(v, v);
    const M ordinary = (len2 > F::set1(1e-30f)) & (len2 < F::set1(1e30f));
    if (ordinary.all()) return v * simd::rsqrt(len2);
    const F m = simd::max(abs(v.x), simd::max(abs(v.y), abs(v.z)));
    const M ok = (m > F::set1(0.0f)) & simd::is_finite(v.x) & simd::is_finite(v.y) & simd::is_finite(v.z);
    const V3 s = {v.x / simd::select(ok, m, F::set1(1.0f)), v.y / simd::select(ok, m, F::set1(1.0f)),
                  v.z / simd::select(ok, m, F::set1(1.0f))};  // not v * (1 / m): 1 / m overflows for subnormal m
    const F inv = simd::select(ok, simd::rsqrt(simd::select(ok, dot(s, s), F::set1(1.0f))), F::set1(0.0f));
    return s * inv;
}
inline V3 transform(const glm::mat4& m, const V3& p) {  // the point m p, w = 1 (float, not exact)
    return {simd::fmadd(F::set1(m[0][0]), p.x,
                        simd::fmadd(F::set1(m[1][0]), p.y, simd::fmadd(F::set1(m[2][0]), p.z, F::set1(m[3][0])))),
            simd::fmadd(F::set1(m[0][1]), p.x,
                        simd::fmadd(F::set1(m[1][1]), p.y, simd::fmadd(F::set1(m[2][1]), p.z, F::set1(m[3][1])))),
            simd::fmadd(F::set1(m[0][2]), p.x,
                        simd::fmadd(F::set1(m[1][2]), p.y, simd::fmadd(F::set1(m[2][2]), p.z, F::set1(m[3][2]))))};
}
inline V3 transform(const glm::mat3& m, const V3& n) {
    return {simd::fmadd(F::set1(m[0][0]), n.x, simd::fmadd(F::set1(m[1][0]), n.y, F::set1(m[2][0]) * n.z)),
            simd::fmadd(F::set1(m[0][1]), n.x, simd::fmadd(F::set1(m[1][1]), n.y, F::set1(m[2][1]) * n.z)),
            simd::fmadd(F::set1(m[0][2]), n.x, simd::fmadd(F::set1(m[1][2]), n.y, F::set1(m[2][2]) * n.z))};
}

// unit_or_zero of K vectors; where all are ordinary, K rsqrts side by side.
template <std::size_t K> inline void unit_or_zero(V3 (&v)[K]) {
    F len2[K];
    bool ordinary = true;
    SCANRAST_UNROLL
    for (std::size_t j = 0; j < K; ++j) {
        len2[j] = dot(v[j], v[j]);
        ordinary = ordinary && ((len2[j] > F::set1(1e-30f)) & (len2[j] < F::set1(1e30f))).all();
    }
    SCANRAST_UNROLL
    for (std::size_t j = 0; j < K; ++j) v[j] = ordinary ? v[j] * simd::rsqrt(len2[j]) : unit_or_zero(v[j]);
}

// The rest of the vector algebra a program may use, GLSL's names.
inline V3 operator*(F s, const V3& a) { return a * s; }
inline V3 operator*(const V3& a, const V3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline V3 operator-(const V3& a) { return {F::set1(0.0f) - a.x, F::set1(0.0f) - a.y, F::set1(0.0f) - a.z}; }
inline V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline F length(const V3& a) { return simd::sqrt(dot(a, a)); }
inline V3 normalize(const V3& a) { return unit_or_zero(a); }  // 0 where a is 0, not NaN
// The mirror direction of incident direction i about unit normal n: i - 2 (n.i) n.
inline V3 reflect(const V3& i, const V3& n) { return i - n * (F::set1(2.0f) * dot(n, i)); }
inline V3 mix(const V3& a, const V3& b, F t) { return a + (b - a) * t; }
inline V3 select(M m, const V3& a, const V3& b) {
    return {simd::select(m, a.x, b.x), simd::select(m, a.y, b.y), simd::select(m, a.z, b.z)};
}

// The clip-space position m p, bit for bit as scanrast::transform_point
// computes it (exact products in double, sums in a fixed order): a vertex
// function that takes its position from here covers exactly the pixels the
// reference and every other SIMD width cover.
inline void transform_point(const glm::mat4& m, const V3& p, F (&clip)[4]) {
    using simd::D;
    constexpr int N = simd::width, DW = simd::double_width;
    alignas(64) float px[N], py[N], pz[N], out[4][N];
    p.x.store(px), p.y.store(py), p.z.store(pz);
    SCANRAST_UNROLL
    for (int h = 0; h < N; h += DW) {
        const D x = D::load_float(px + h), y = D::load_float(py + h), z = D::load_float(pz + h);
        SCANRAST_UNROLL
        for (int r = 0; r < 4; ++r)
            (((D::set1(m[0][r]) * x + D::set1(m[1][r]) * y) + D::set1(m[2][r]) * z) + D::set1(m[3][r]))
                .store_float(out[r] + h);
    }
    SCANRAST_UNROLL
    for (int r = 0; r < 4; ++r) clip[r] = F::load(out[r]);
}
// m v for a direction (the normal matrix times a normal, say), in float.
inline V3 transform_vector(const glm::mat3& m, const V3& v) { return transform(m, v); }
inline V3 transform_point3(const glm::mat4& m, const V3& p) { return transform(m, p); }  // w = 1, float
inline V3 splat3(glm::vec3 v) { return splat(v); }
}  // namespace lanes

}  // namespace scanrast::fast::SCANRAST_PASS_NS
