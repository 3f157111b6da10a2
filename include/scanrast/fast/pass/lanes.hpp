// SIMD lane types of one pass of the fast path (see fast/foreach_pass.hpp):
// F (float lanes), I (int32 lanes), M (a lane mask) and D (double lanes,
// half as many). The pass's width SCANRAST_PASS_WIDTH picks them: 16
// AVX-512, 8 AVX2 + FMA, 4 SSE2, 1 scalar. The fast path is written once
// over these types; each pass compiles it again in a namespace of its own.
//
// Every function here gets the pass's instruction set: from the target
// region the pass is compiled in, and, for the operators defined as
// friends (which GCC leaves out of such a region), from SCANRAST_PASS_ATTR.
// No include guard: compiled once per pass.

#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

// GCC 12 (bug 105593) warns about its own intrinsics' self-initialised
// "undefined" vectors wherever they are inlined; the lane code is compiled
// with those two warnings off (the state is restored at the end).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Without optimisation its AVX-512 gathers are macros that cast masks to
// signed types, which -Wsign-conversion reports in the consumer's build.
#pragma GCC diagnostic ignored "-Wsign-conversion"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS::simd {

inline constexpr int width = SCANRAST_PASS_WIDTH;
inline constexpr int double_width = width > 1 ? width / 2 : 1;

// Row `row` of lanes in rows of 4 (load_rows, store_rows): the address
// p + row * stride, worked out on integers. A row beyond the buffer has
// every lane masked: its masked move touches no memory (masked lanes do
// not fault), and no pointer arithmetic leaves the buffer.
template <class T> SCANRAST_ROWS_INLINE T* row_address(T* p, std::ptrdiff_t stride, int row) {
    return reinterpret_cast<T*>(reinterpret_cast<std::uintptr_t>(p) +
                                std::uintptr_t(row * stride * std::ptrdiff_t(sizeof(T))));
}

#if SCANRAST_PASS_WIDTH == 16
inline constexpr const char* name = "avx512";
struct M {
    __mmask16 m;
    friend SCANRAST_PASS_ATTR M operator&(M a, M b) { return {__mmask16(a.m & b.m)}; }
    friend SCANRAST_PASS_ATTR M operator|(M a, M b) { return {__mmask16(a.m | b.m)}; }
    friend SCANRAST_PASS_ATTR M operator~(M a) { return {__mmask16(~a.m)}; }
    std::uint32_t bits() const { return m; }
    bool any() const { return m != 0; }
    bool all() const { return m == 0xffff; }
    static M first(int n) { return {__mmask16(n >= 16 ? 0xffff : n <= 0 ? 0 : (1u << n) - 1u)}; }  // lanes [0, n)
};
struct I;
struct F {
    __m512 v;
    static F set1(float x) { return {_mm512_set1_ps(x)}; }
    static F load(const float* p) { return {_mm512_loadu_ps(p)}; }
    static F load(const float* p, M m) { return {_mm512_maskz_loadu_ps(m.m, p)}; }
    void store(float* p) const { _mm512_storeu_ps(p, v); }
    void store(float* p, M m) const { _mm512_mask_storeu_ps(p, m.m, v); }
    // Lanes in rows of 4: lane i is p[(i / 4) * stride + i % 4] (see row_address).
    SCANRAST_ROWS_INLINE static F load_rows(const float* p, std::ptrdiff_t stride, M m) {
        __m512 r = _mm512_castps128_ps512(_mm_maskz_loadu_ps(__mmask8(m.m & 15u), p));
        r = _mm512_insertf32x4(r, _mm_maskz_loadu_ps(__mmask8(m.m >> 4 & 15u), row_address(p, stride, 1)), 1);
        r = _mm512_insertf32x4(r, _mm_maskz_loadu_ps(__mmask8(m.m >> 8 & 15u), row_address(p, stride, 2)), 2);
        return {_mm512_insertf32x4(r, _mm_maskz_loadu_ps(__mmask8(m.m >> 12), row_address(p, stride, 3)), 3)};
    }
    SCANRAST_ROWS_INLINE void store_rows(float* p, std::ptrdiff_t stride, M m) const {
        _mm_mask_storeu_ps(p, __mmask8(m.m & 15u), _mm512_castps512_ps128(v));
        _mm_mask_storeu_ps(row_address(p, stride, 1), __mmask8(m.m >> 4 & 15u), _mm512_extractf32x4_ps(v, 1));
        _mm_mask_storeu_ps(row_address(p, stride, 2), __mmask8(m.m >> 8 & 15u), _mm512_extractf32x4_ps(v, 2));
        _mm_mask_storeu_ps(row_address(p, stride, 3), __mmask8(m.m >> 12), _mm512_extractf32x4_ps(v, 3));
    }
    static F ramp() { return {_mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)}; }
    friend SCANRAST_PASS_ATTR F operator+(F a, F b) { return {_mm512_add_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator-(F a, F b) { return {_mm512_sub_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator*(F a, F b) { return {_mm512_mul_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator/(F a, F b) { return {_mm512_div_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator<(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator<=(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator>(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator>=(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator==(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator!=(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
};
inline F fmadd(F a, F b, F c) { return {_mm512_fmadd_ps(a.v, b.v, c.v)}; }
inline F min(F a, F b) { return {_mm512_min_ps(a.v, b.v)}; }
inline F max(F a, F b) { return {_mm512_max_ps(a.v, b.v)}; }
inline F sqrt(F a) { return {_mm512_sqrt_ps(a.v)}; }
inline F select(M m, F a, F b) { return {_mm512_mask_blend_ps(m.m, b.v, a.v)}; }
inline F rcp_estimate(F a) { return {_mm512_rcp14_ps(a.v)}; }
inline F rsqrt_estimate(F a) { return {_mm512_rsqrt14_ps(a.v)}; }
inline M is_finite(F a) { return {_mm512_cmp_ps_mask(_mm512_sub_ps(a.v, a.v), _mm512_setzero_ps(), _CMP_EQ_OQ)}; }
struct I {
    __m512i v;
    static I set1(std::int32_t x) { return {_mm512_set1_epi32(x)}; }
    static I load(const std::int32_t* p) { return {_mm512_loadu_si512(p)}; }
    void store(std::int32_t* p) const { _mm512_storeu_si512(p, v); }
    void store(std::uint32_t* p, M m) const { _mm512_mask_storeu_epi32(p, m.m, v); }
    SCANRAST_ROWS_INLINE void store_rows(std::uint32_t* p, std::ptrdiff_t stride, M m) const {  // as F::store_rows
        _mm_mask_storeu_epi32(p, __mmask8(m.m & 15u), _mm512_castsi512_si128(v));
        _mm_mask_storeu_epi32(row_address(p, stride, 1), __mmask8(m.m >> 4 & 15u), _mm512_extracti32x4_epi32(v, 1));
        _mm_mask_storeu_epi32(row_address(p, stride, 2), __mmask8(m.m >> 8 & 15u), _mm512_extracti32x4_epi32(v, 2));
        _mm_mask_storeu_epi32(row_address(p, stride, 3), __mmask8(m.m >> 12), _mm512_extracti32x4_epi32(v, 3));
    }
    static I ramp() { return {_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)}; }
    // Lanes base[index[i]].
    static I gather(const std::int32_t* base, I index) { return {_mm512_i32gather_epi32(index.v, base, 4)}; }
    friend SCANRAST_PASS_ATTR I operator*(I a, I b) { return {_mm512_mullo_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator+(I a, I b) { return {_mm512_add_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator-(I a, I b) { return {_mm512_sub_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator|(I a, I b) { return {_mm512_or_si512(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator&(I a, I b) { return {_mm512_and_si512(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator>=(I a, I b) { return {_mm512_cmpge_epi32_mask(a.v, b.v)}; }
    template <int S> I shl() const { return {_mm512_slli_epi32(v, S)}; }
    template <int S> I shr() const { return {_mm512_srai_epi32(v, S)}; }
};
inline I round_to_int(F a) { return {_mm512_cvtps_epi32(a.v)}; }  // round half to even (default MXCSR)
inline I min(I a, I b) { return {_mm512_min_epi32(a.v, b.v)}; }
inline I max(I a, I b) { return {_mm512_max_epi32(a.v, b.v)}; }
inline I truncate_to_int(F a) { return {_mm512_cvttps_epi32(a.v)}; }
inline F to_float(I a) { return {_mm512_cvtepi32_ps(a.v)}; }
inline I as_int(F a) { return {_mm512_castps_si512(a.v)}; }
inline F as_float(I a) { return {_mm512_castsi512_ps(a.v)}; }
// RGBA8 pixels (r | g << 8 | b << 16 | 255 << 24) from int lanes, each
// channel saturated to [0, 255].
SCANRAST_ROWS_INLINE I pack_rgba8(I r, I g, I b, I a) {
    // Within each 128-bit lane: bytes r0-3 b0-3 g0-3 a0-3, then reordered by pixel.
    const __m512i rb = _mm512_packs_epi32(r.v, b.v), ga = _mm512_packs_epi32(g.v, a.v);
    const __m512i order = _mm512_broadcast_i32x4(_mm_setr_epi8(0, 8, 4, 12, 1, 9, 5, 13, 2, 10, 6, 14, 3, 11, 7, 15));
    return {_mm512_shuffle_epi8(_mm512_packus_epi16(rb, ga), order)};
}
// `width` records of eight 32-bit values, two per vector: pairs[p] holds
// lanes 2 p and 2 p + 1 of rows[0..7]. Per 128-bit lane, unpacks and
// shuffles make 4 x 4 transposes; lane shuffles then pair each record's
// two halves.
inline void transpose_records8(const F (&rows)[8], __m512 (&pairs)[8]) {
    __m512 t[8], u[8];
    SCANRAST_UNROLL
    for (int k = 0; k < 4; ++k) {
        t[2 * k] = _mm512_unpacklo_ps(rows[2 * k].v, rows[2 * k + 1].v);
        t[2 * k + 1] = _mm512_unpackhi_ps(rows[2 * k].v, rows[2 * k + 1].v);
    }
    // u[j], u[4 + j]: values 0-3 and 4-7 of record 4 L + j, in 128-bit lane L.
    SCANRAST_UNROLL
    for (int h = 0; h < 2; ++h) {
        u[4 * h] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(1, 0, 1, 0));
        u[4 * h + 1] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(3, 2, 3, 2));
        u[4 * h + 2] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(1, 0, 1, 0));
        u[4 * h + 3] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(3, 2, 3, 2));
    }
    SCANRAST_UNROLL
    for (int j = 0; j < 4; j += 2) {  // records 4 L + j and 4 L + j + 1 in one vector
        const __m512 a01 = _mm512_shuffle_f32x4(u[j], u[4 + j], _MM_SHUFFLE(1, 0, 1, 0));
        const __m512 b01 = _mm512_shuffle_f32x4(u[j + 1], u[5 + j], _MM_SHUFFLE(1, 0, 1, 0));
        const __m512 a23 = _mm512_shuffle_f32x4(u[j], u[4 + j], _MM_SHUFFLE(3, 2, 3, 2));
        const __m512 b23 = _mm512_shuffle_f32x4(u[j + 1], u[5 + j], _MM_SHUFFLE(3, 2, 3, 2));
        pairs[j / 2] = _mm512_shuffle_f32x4(a01, b01, _MM_SHUFFLE(2, 0, 2, 0));
        pairs[2 + j / 2] = _mm512_shuffle_f32x4(a01, b01, _MM_SHUFFLE(3, 1, 3, 1));
        pairs[4 + j / 2] = _mm512_shuffle_f32x4(a23, b23, _MM_SHUFFLE(2, 0, 2, 0));
        pairs[6 + j / 2] = _mm512_shuffle_f32x4(a23, b23, _MM_SHUFFLE(3, 1, 3, 1));
    }
}
// `width` records of eight 32-bit values: record i (at dst + 32 i bytes)
// holds lane i of rows[0..7].
SCANRAST_ROWS_INLINE void store_records8(const F (&rows)[8], void* dst) {
    __m512 pairs[8];
    transpose_records8(rows, pairs);
    float* out = static_cast<float*>(dst);
    SCANRAST_UNROLL
    for (int p = 0; p < 8; ++p) _mm512_storeu_ps(out + 16 * p, pairs[p]);
}
// `width` records of six 32-bit values: record i (at dst + 24 i bytes)
// holds lane i of rows[0..5]. Transposed as eight-value records, then each
// output vector (16 values, parts of three records) gathered from the two
// record pairs it spans by one two-source permute.
SCANRAST_ROWS_INLINE void store_records6(const F (&rows)[6], void* dst) {
    const F zero = F::set1(0.0f);
    const F rows8[8] = {rows[0], rows[1], rows[2], rows[3], rows[4], rows[5], zero, zero};
    __m512 pairs[8];
    transpose_records8(rows8, pairs);
    // Output vector j holds values 16 j .. 16 j + 15 of the records laid end
    // to end: value w is field w % 6 of record w / 6, in pair w / 12.
    struct Table {
        std::int32_t first[6];
        std::int32_t index[6][16];
    };
    static constexpr Table table = [] {
        Table t{};
        SCANRAST_UNROLL
        for (int j = 0; j < 6; ++j) {
            t.first[j] = 16 * j / 12;
            SCANRAST_UNROLL
            for (int k = 0; k < 16; ++k) {
                const int w = 16 * j + k, record = w / 6;
                t.index[j][k] = (record / 2 - t.first[j]) * 16 + record % 2 * 8 + w % 6;
            }
        }
        return t;
    }();
    float* out = static_cast<float*>(dst);
    SCANRAST_UNROLL
    for (int j = 0; j < 6; ++j) {
        const __m512i index = _mm512_loadu_si512(table.index[j]);
        const int p = table.first[j];
        _mm512_storeu_ps(out + 16 * j, _mm512_permutex2var_ps(pairs[p], index, pairs[p + 1]));
    }
}
// Lanes x, y, z of `width` consecutive 3-float records at p (arrays of
// glm::vec3), by two two-source permutes per component.
inline void load_vec3(const float* p, F& x, F& y, F& z) {
    const __m512 v0 = _mm512_loadu_ps(p), v1 = _mm512_loadu_ps(p + 16), v2 = _mm512_loadu_ps(p + 32);
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    F* out[3] = {&x, &y, &z};
    SCANRAST_UNROLL
    for (int c = 0; c < 3; ++c) {
        // Element e = 3 i + c of the 48: from v0, v1 (e < 32), else from v2.
        const __m512i e = _mm512_add_epi32(_mm512_mullo_epi32(lane, _mm512_set1_epi32(3)), _mm512_set1_epi32(c));
        const __m512 low = _mm512_permutex2var_ps(v0, _mm512_and_si512(e, _mm512_set1_epi32(31)), v1);
        const __mmask16 high = _mm512_cmpge_epi32_mask(e, _mm512_set1_epi32(32));
        const __m512i from2 = _mm512_mask_sub_epi32(lane, high, e, _mm512_set1_epi32(16));  // 16 + (e - 32)
        out[c]->v = _mm512_permutex2var_ps(low, from2, v2);
    }
}
struct D {
    __m512d v;
    static D set1(double x) { return {_mm512_set1_pd(x)}; }
    static D load_float(const float* p) { return {_mm512_cvtps_pd(_mm256_loadu_ps(p))}; }
    static D load_int(const std::int32_t* p) {
        return {_mm512_cvtepi32_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)))};
    }
    void store_float(float* p) const { _mm256_storeu_ps(p, _mm512_cvtpd_ps(v)); }
    void store_rounded(std::int32_t* p) const {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm512_cvtpd_epi32(v));
    }
    friend SCANRAST_PASS_ATTR D operator+(D a, D b) { return {_mm512_add_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a, D b) { return {_mm512_sub_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator*(D a, D b) { return {_mm512_mul_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a) { return {_mm512_sub_pd(_mm512_setzero_pd(), a.v)}; }
    // Lane mask bits of a < b (NaN: false).
    friend SCANRAST_PASS_ATTR std::uint32_t operator<(D a, D b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ); }
    friend SCANRAST_PASS_ATTR std::uint32_t operator>(D a, D b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ); }
};
inline D min(D a, D b) { return {_mm512_min_pd(a.v, b.v)}; }
inline D max(D a, D b) { return {_mm512_max_pd(a.v, b.v)}; }

#elif SCANRAST_PASS_WIDTH == 8
inline constexpr const char* name = "avx2";
struct M {
    __m256 m;  // all-ones or all-zeros lanes
    friend SCANRAST_PASS_ATTR M operator&(M a, M b) { return {_mm256_and_ps(a.m, b.m)}; }
    friend SCANRAST_PASS_ATTR M operator|(M a, M b) { return {_mm256_or_ps(a.m, b.m)}; }
    friend SCANRAST_PASS_ATTR M operator~(M a) {
        return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))};
    }
    std::uint32_t bits() const { return std::uint32_t(_mm256_movemask_ps(m)); }
    bool any() const { return bits() != 0; }
    bool all() const { return bits() == 0xff; }
    static M first(int n) {
        return {
            _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)))};
    }
    __m256i as_int() const { return _mm256_castps_si256(m); }
    __m128i low() const { return _mm256_castsi256_si128(as_int()); }  // lanes 0-3, 4-7
    __m128i high() const { return _mm256_extractf128_si256(as_int(), 1); }
};
struct F {
    __m256 v;
    static F set1(float x) { return {_mm256_set1_ps(x)}; }
    static F load(const float* p) { return {_mm256_loadu_ps(p)}; }
    static F load(const float* p, M m) { return {_mm256_maskload_ps(p, m.as_int())}; }
    void store(float* p) const { _mm256_storeu_ps(p, v); }
    void store(float* p, M m) const { _mm256_maskstore_ps(p, m.as_int(), v); }
    // Lanes in rows of 4: lane i is p[(i / 4) * stride + i % 4] (see row_address).
    SCANRAST_ROWS_INLINE static F load_rows(const float* p, std::ptrdiff_t stride, M m) {
        const __m128 lo = _mm_maskload_ps(p, m.low());
        return {
            _mm256_insertf128_ps(_mm256_castps128_ps256(lo), _mm_maskload_ps(row_address(p, stride, 1), m.high()), 1)};
    }
    SCANRAST_ROWS_INLINE void store_rows(float* p, std::ptrdiff_t stride, M m) const {
        _mm_maskstore_ps(p, m.low(), _mm256_castps256_ps128(v));
        _mm_maskstore_ps(row_address(p, stride, 1), m.high(), _mm256_extractf128_ps(v, 1));
    }
    static F ramp() { return {_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7)}; }
    friend SCANRAST_PASS_ATTR F operator+(F a, F b) { return {_mm256_add_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator-(F a, F b) { return {_mm256_sub_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator*(F a, F b) { return {_mm256_mul_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator/(F a, F b) { return {_mm256_div_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator<(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator<=(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator>(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator>=(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator==(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
    friend SCANRAST_PASS_ATTR M operator!=(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_NEQ_UQ)}; }
};
inline F fmadd(F a, F b, F c) { return {_mm256_fmadd_ps(a.v, b.v, c.v)}; }
inline F min(F a, F b) { return {_mm256_min_ps(a.v, b.v)}; }
inline F max(F a, F b) { return {_mm256_max_ps(a.v, b.v)}; }
inline F sqrt(F a) { return {_mm256_sqrt_ps(a.v)}; }
inline F select(M m, F a, F b) { return {_mm256_blendv_ps(b.v, a.v, m.m)}; }
// rcpps flushes subnormal inputs (1 / w for w near 1e38) to infinity: divide.
inline F rcp_estimate(F a) { return {_mm256_div_ps(_mm256_set1_ps(1.0f), a.v)}; }
inline F rsqrt_estimate(F a) { return {_mm256_rsqrt_ps(a.v)}; }
inline M is_finite(F a) { return {_mm256_cmp_ps(_mm256_sub_ps(a.v, a.v), _mm256_setzero_ps(), _CMP_EQ_OQ)}; }
struct I {
    __m256i v;
    static I set1(std::int32_t x) { return {_mm256_set1_epi32(x)}; }
    static I load(const std::int32_t* p) { return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))}; }
    void store(std::int32_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    void store(std::uint32_t* p, M m) const { _mm256_maskstore_epi32(reinterpret_cast<int*>(p), m.as_int(), v); }
    SCANRAST_ROWS_INLINE void store_rows(std::uint32_t* p, std::ptrdiff_t stride, M m) const {  // as F::store_rows
        _mm_maskstore_epi32(reinterpret_cast<int*>(p), m.low(), _mm256_castsi256_si128(v));
        _mm_maskstore_epi32(reinterpret_cast<int*>(row_address(p, stride, 1)), m.high(),
                            _mm256_extracti128_si256(v, 1));
    }
    static I ramp() { return {_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)}; }
    static I gather(const std::int32_t* base, I index) { return {_mm256_i32gather_epi32(base, index.v, 4)}; }
    friend SCANRAST_PASS_ATTR I operator*(I a, I b) { return {_mm256_mullo_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator+(I a, I b) { return {_mm256_add_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator-(I a, I b) { return {_mm256_sub_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator|(I a, I b) { return {_mm256_or_si256(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator&(I a, I b) { return {_mm256_and_si256(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator>=(I a, I b) {
        return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, _mm256_sub_epi32(b.v, _mm256_set1_epi32(1))))};
    }
    template <int S> I shl() const { return {_mm256_slli_epi32(v, S)}; }
    template <int S> I shr() const { return {_mm256_srai_epi32(v, S)}; }
};
inline I round_to_int(F a) { return {_mm256_cvtps_epi32(a.v)}; }
inline I min(I a, I b) { return {_mm256_min_epi32(a.v, b.v)}; }
inline I max(I a, I b) { return {_mm256_max_epi32(a.v, b.v)}; }
inline I truncate_to_int(F a) { return {_mm256_cvttps_epi32(a.v)}; }
inline F to_float(I a) { return {_mm256_cvtepi32_ps(a.v)}; }
inline I as_int(F a) { return {_mm256_castps_si256(a.v)}; }
inline F as_float(I a) { return {_mm256_castsi256_ps(a.v)}; }
SCANRAST_ROWS_INLINE I pack_rgba8(I r, I g, I b, I a) {
    // Within each 128-bit lane: bytes r0-3 b0-3 g0-3 a0-3, then reordered by pixel.
    const __m256i rb = _mm256_packs_epi32(r.v, b.v), ga = _mm256_packs_epi32(g.v, a.v);
    const __m256i order = _mm256_setr_epi8(0, 8, 4, 12, 1, 9, 5, 13, 2, 10, 6, 14, 3, 11, 7, 15, 0, 8, 4, 12, 1, 9, 5,
                                           13, 2, 10, 6, 14, 3, 11, 7, 15);
    return {_mm256_shuffle_epi8(_mm256_packus_epi16(rb, ga), order)};
}
// `width` records of eight 32-bit values: record i holds lane i of rows[0..7].
SCANRAST_ROWS_INLINE void store_records8(const F (&rows)[8], void* dst) {
    __m256 t[8], u[8];
    SCANRAST_UNROLL
    for (int k = 0; k < 4; ++k) {
        t[2 * k] = _mm256_unpacklo_ps(rows[2 * k].v, rows[2 * k + 1].v);
        t[2 * k + 1] = _mm256_unpackhi_ps(rows[2 * k].v, rows[2 * k + 1].v);
    }
    // u[j], u[4 + j]: values 0-3 and 4-7 of record 4 L + j, in 128-bit lane L.
    SCANRAST_UNROLL
    for (int h = 0; h < 2; ++h) {
        u[4 * h] = _mm256_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(1, 0, 1, 0));
        u[4 * h + 1] = _mm256_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(3, 2, 3, 2));
        u[4 * h + 2] = _mm256_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(1, 0, 1, 0));
        u[4 * h + 3] = _mm256_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(3, 2, 3, 2));
    }
    float* out = static_cast<float*>(dst);
    SCANRAST_UNROLL
    for (int j = 0; j < 4; ++j) {
        _mm256_storeu_ps(out + 8 * j, _mm256_permute2f128_ps(u[j], u[4 + j], 0x20));
        _mm256_storeu_ps(out + 8 * (4 + j), _mm256_permute2f128_ps(u[j], u[4 + j], 0x31));
    }
}
struct D {
    __m256d v;
    static D set1(double x) { return {_mm256_set1_pd(x)}; }
    static D load_float(const float* p) { return {_mm256_cvtps_pd(_mm_loadu_ps(p))}; }
    static D load_int(const std::int32_t* p) {
        return {_mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))};
    }
    void store_float(float* p) const { _mm_storeu_ps(p, _mm256_cvtpd_ps(v)); }
    void store_rounded(std::int32_t* p) const {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm256_cvtpd_epi32(v));
    }
    friend SCANRAST_PASS_ATTR D operator+(D a, D b) { return {_mm256_add_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a, D b) { return {_mm256_sub_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator*(D a, D b) { return {_mm256_mul_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a) { return {_mm256_sub_pd(_mm256_setzero_pd(), a.v)}; }
    friend SCANRAST_PASS_ATTR std::uint32_t operator<(D a, D b) {
        return std::uint32_t(_mm256_movemask_pd(_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)));
    }
    friend SCANRAST_PASS_ATTR std::uint32_t operator>(D a, D b) {
        return std::uint32_t(_mm256_movemask_pd(_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)));
    }
};
inline D min(D a, D b) { return {_mm256_min_pd(a.v, b.v)}; }
inline D max(D a, D b) { return {_mm256_max_pd(a.v, b.v)}; }

#elif SCANRAST_PASS_WIDTH == 4
inline constexpr const char* name = "sse2";
struct M {
    __m128 m;
    friend SCANRAST_PASS_ATTR M operator&(M a, M b) { return {_mm_and_ps(a.m, b.m)}; }
    friend SCANRAST_PASS_ATTR M operator|(M a, M b) { return {_mm_or_ps(a.m, b.m)}; }
    friend SCANRAST_PASS_ATTR M operator~(M a) { return {_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1)))}; }
    std::uint32_t bits() const { return std::uint32_t(_mm_movemask_ps(m)); }
    bool any() const { return bits() != 0; }
    bool all() const { return bits() == 0xf; }
    static M first(int n) { return {_mm_castsi128_ps(_mm_cmplt_epi32(_mm_setr_epi32(0, 1, 2, 3), _mm_set1_epi32(n)))}; }
};
struct F {
    __m128 v;
    static F set1(float x) { return {_mm_set1_ps(x)}; }
    static F load(const float* p) { return {_mm_loadu_ps(p)}; }
    static F load(const float* p, M m) {
        if (m.all()) return load(p);
        alignas(16) float t[4] = {0, 0, 0, 0};
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i)
            if (m.bits() & (1u << i)) t[i] = p[i];
        return {_mm_load_ps(t)};
    }
    void store(float* p) const { _mm_storeu_ps(p, v); }
    void store(float* p, M m) const {
        if (m.all()) return store(p);
        alignas(16) float t[4];
        _mm_store_ps(t, v);
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i)
            if (m.bits() & (1u << i)) p[i] = t[i];
    }
    // Lanes in rows of 4: one row.
    static F load_rows(const float* p, std::ptrdiff_t, M m) { return load(p, m); }
    void store_rows(float* p, std::ptrdiff_t, M m) const { store(p, m); }
    static F ramp() { return {_mm_setr_ps(0, 1, 2, 3)}; }
    friend SCANRAST_PASS_ATTR F operator+(F a, F b) { return {_mm_add_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator-(F a, F b) { return {_mm_sub_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator*(F a, F b) { return {_mm_mul_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR F operator/(F a, F b) { return {_mm_div_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator<(F a, F b) { return {_mm_cmplt_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator<=(F a, F b) { return {_mm_cmple_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator>(F a, F b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator>=(F a, F b) { return {_mm_cmpge_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator==(F a, F b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator!=(F a, F b) { return {_mm_cmpneq_ps(a.v, b.v)}; }
};
inline F fmadd(F a, F b, F c) { return {_mm_add_ps(_mm_mul_ps(a.v, b.v), c.v)}; }
inline F min(F a, F b) { return {_mm_min_ps(a.v, b.v)}; }
inline F max(F a, F b) { return {_mm_max_ps(a.v, b.v)}; }
inline F sqrt(F a) { return {_mm_sqrt_ps(a.v)}; }
inline F select(M m, F a, F b) { return {_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v))}; }
// rcpps flushes subnormal inputs (1 / w for w near 1e38) to infinity: divide.
inline F rcp_estimate(F a) { return {_mm_div_ps(_mm_set1_ps(1.0f), a.v)}; }
inline F rsqrt_estimate(F a) { return {_mm_rsqrt_ps(a.v)}; }
inline M is_finite(F a) { return {_mm_cmpeq_ps(_mm_sub_ps(a.v, a.v), _mm_setzero_ps())}; }
struct I {
    __m128i v;
    static I set1(std::int32_t x) { return {_mm_set1_epi32(x)}; }
    static I load(const std::int32_t* p) { return {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))}; }
    void store(std::int32_t* p) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    void store(std::uint32_t* p, M m) const {
        if (m.all()) return _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v);
        alignas(16) std::uint32_t t[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(t), v);
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i)
            if (m.bits() & (1u << i)) std::memcpy(p + i, t + i, 4);  // p may point into RGBA8 pixels
    }
    void store_rows(std::uint32_t* p, std::ptrdiff_t, M m) const { store(p, m); }
    static I ramp() { return {_mm_setr_epi32(0, 1, 2, 3)}; }
    static I gather(const std::int32_t* base, I index) {
        alignas(16) std::int32_t k[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(k), index.v);
        return {_mm_setr_epi32(base[k[0]], base[k[1]], base[k[2]], base[k[3]])};
    }
    // SSE2 has no 32-bit multiply: the low halves of two 32x32 products.
    friend SCANRAST_PASS_ATTR I operator*(I a, I b) {
        const __m128i even = _mm_mul_epu32(a.v, b.v);
        const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a.v, 4), _mm_srli_si128(b.v, 4));
        return {_mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                   _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)))};
    }
    friend SCANRAST_PASS_ATTR I operator+(I a, I b) { return {_mm_add_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator-(I a, I b) { return {_mm_sub_epi32(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator|(I a, I b) { return {_mm_or_si128(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR I operator&(I a, I b) { return {_mm_and_si128(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR M operator>=(I a, I b) {
        return {_mm_castsi128_ps(_mm_cmpgt_epi32(a.v, _mm_sub_epi32(b.v, _mm_set1_epi32(1))))};
    }
    template <int S> I shl() const { return {_mm_slli_epi32(v, S)}; }
    template <int S> I shr() const { return {_mm_srai_epi32(v, S)}; }
};
inline I round_to_int(F a) { return {_mm_cvtps_epi32(a.v)}; }
// SSE2 has no 32-bit min and max: compare and blend.
inline I min(I a, I b) {
    const __m128i gt = _mm_cmpgt_epi32(a.v, b.v);
    return {_mm_or_si128(_mm_and_si128(gt, b.v), _mm_andnot_si128(gt, a.v))};
}
inline I max(I a, I b) {
    const __m128i gt = _mm_cmpgt_epi32(a.v, b.v);
    return {_mm_or_si128(_mm_and_si128(gt, a.v), _mm_andnot_si128(gt, b.v))};
}
inline I truncate_to_int(F a) { return {_mm_cvttps_epi32(a.v)}; }
inline F to_float(I a) { return {_mm_cvtepi32_ps(a.v)}; }
SCANRAST_ROWS_INLINE I pack_rgba8(I r, I g, I b, I a) {
    // Bytes r0-3 b0-3 g0-3 a0-3 (saturating packs), then interleaved by
    // pixel with two unpacks (SSE2 has no byte shuffle).
    const __m128i x = _mm_packus_epi16(_mm_packs_epi32(r.v, b.v), _mm_packs_epi32(g.v, a.v));
    const __m128i y = _mm_unpacklo_epi8(x, _mm_srli_si128(x, 8));  // r0 g0 r1 g1 .. b0 a0 b1 a1 ..
    return {_mm_unpacklo_epi16(y, _mm_srli_si128(y, 8))};
}
// `width` records of eight 32-bit values: record i holds lane i of rows[0..7].
SCANRAST_ROWS_INLINE void store_records8(const F (&rows)[8], void* dst) {
    float* out = static_cast<float*>(dst);
    SCANRAST_UNROLL
    for (int h = 0; h < 2; ++h) {  // values 0-3, then 4-7: a 4 x 4 transpose each
        __m128 r0 = rows[4 * h].v, r1 = rows[4 * h + 1].v, r2 = rows[4 * h + 2].v, r3 = rows[4 * h + 3].v;
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_storeu_ps(out + 4 * h, r0);
        _mm_storeu_ps(out + 8 + 4 * h, r1);
        _mm_storeu_ps(out + 16 + 4 * h, r2);
        _mm_storeu_ps(out + 24 + 4 * h, r3);
    }
}
inline I as_int(F a) { return {_mm_castps_si128(a.v)}; }
inline F as_float(I a) { return {_mm_castsi128_ps(a.v)}; }
struct D {
    __m128d v;
    static D set1(double x) { return {_mm_set1_pd(x)}; }
    static D load_float(const float* p) {
        return {_mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))))};
    }
    static D load_int(const std::int32_t* p) {
        return {_mm_cvtepi32_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)))};
    }
    void store_float(float* p) const {
        _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_castps_si128(_mm_cvtpd_ps(v)));
    }
    void store_rounded(std::int32_t* p) const { _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_cvtpd_epi32(v)); }
    friend SCANRAST_PASS_ATTR D operator+(D a, D b) { return {_mm_add_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a, D b) { return {_mm_sub_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator*(D a, D b) { return {_mm_mul_pd(a.v, b.v)}; }
    friend SCANRAST_PASS_ATTR D operator-(D a) { return {_mm_sub_pd(_mm_setzero_pd(), a.v)}; }
    friend SCANRAST_PASS_ATTR std::uint32_t operator<(D a, D b) {
        return std::uint32_t(_mm_movemask_pd(_mm_cmplt_pd(a.v, b.v)));
    }
    friend SCANRAST_PASS_ATTR std::uint32_t operator>(D a, D b) {
        return std::uint32_t(_mm_movemask_pd(_mm_cmpgt_pd(a.v, b.v)));
    }
};
inline D min(D a, D b) { return {_mm_min_pd(a.v, b.v)}; }
inline D max(D a, D b) { return {_mm_max_pd(a.v, b.v)}; }

#else
inline constexpr const char* name = "scalar";
struct M {
    bool m;
    friend SCANRAST_PASS_ATTR M operator&(M a, M b) { return {a.m && b.m}; }
    friend SCANRAST_PASS_ATTR M operator|(M a, M b) { return {a.m || b.m}; }
    friend SCANRAST_PASS_ATTR M operator~(M a) { return {!a.m}; }
    std::uint32_t bits() const { return m ? 1u : 0u; }
    bool any() const { return m; }
    bool all() const { return m; }
    static M first(int n) { return {n > 0}; }
};
struct F {
    float v;
    static F set1(float x) { return {x}; }
    static F load(const float* p) { return {*p}; }
    static F load(const float* p, M m) { return {m.m ? *p : 0.0f}; }
    void store(float* p) const { *p = v; }
    void store(float* p, M m) const {
        if (m.m) *p = v;
    }
    // Lanes in rows of 4: one row of one lane.
    static F load_rows(const float* p, std::ptrdiff_t, M m) { return load(p, m); }
    void store_rows(float* p, std::ptrdiff_t, M m) const { store(p, m); }
    static F ramp() { return {0.0f}; }
    friend SCANRAST_PASS_ATTR F operator+(F a, F b) { return {a.v + b.v}; }
    friend SCANRAST_PASS_ATTR F operator-(F a, F b) { return {a.v - b.v}; }
    friend SCANRAST_PASS_ATTR F operator*(F a, F b) { return {a.v * b.v}; }
    friend SCANRAST_PASS_ATTR F operator/(F a, F b) { return {a.v / b.v}; }
    friend SCANRAST_PASS_ATTR M operator<(F a, F b) { return {a.v < b.v}; }
    friend SCANRAST_PASS_ATTR M operator<=(F a, F b) { return {a.v <= b.v}; }
    friend SCANRAST_PASS_ATTR M operator>(F a, F b) { return {a.v > b.v}; }
    friend SCANRAST_PASS_ATTR M operator>=(F a, F b) { return {a.v >= b.v}; }
    friend SCANRAST_PASS_ATTR M operator==(F a, F b) { return {a.v == b.v}; }
    friend SCANRAST_PASS_ATTR M operator!=(F a, F b) { return {a.v != b.v}; }
};
inline F fmadd(F a, F b, F c) { return {a.v * b.v + c.v}; }
inline F min(F a, F b) { return {b.v < a.v ? b.v : a.v}; }
inline F max(F a, F b) { return {b.v > a.v ? b.v : a.v}; }
inline F sqrt(F a) { return {std::sqrt(a.v)}; }
inline F select(M m, F a, F b) { return {m.m ? a.v : b.v}; }
inline F rcp_estimate(F a) { return {1.0f / a.v}; }
inline F rsqrt_estimate(F a) { return {1.0f / std::sqrt(a.v)}; }
inline M is_finite(F a) { return {std::isfinite(a.v)}; }
struct I {
    std::int32_t v;
    static I set1(std::int32_t x) { return {x}; }
    static I load(const std::int32_t* p) { return {*p}; }
    void store(std::int32_t* p) const { *p = v; }
    void store(std::uint32_t* p, M m) const {
        if (m.m) std::memcpy(p, &v, 4);  // p may point into RGBA8 pixels
    }
    void store_rows(std::uint32_t* p, std::ptrdiff_t, M m) const { store(p, m); }
    static I ramp() { return {0}; }
    static I gather(const std::int32_t* base, I index) { return {base[index.v]}; }
    friend SCANRAST_PASS_ATTR I operator*(I a, I b) { return {std::int32_t(std::uint32_t(a.v) * std::uint32_t(b.v))}; }
    // Wrapping, as the vector instructions do (the fast path never relies on it).
    friend SCANRAST_PASS_ATTR I operator+(I a, I b) { return {std::int32_t(std::uint32_t(a.v) + std::uint32_t(b.v))}; }
    friend SCANRAST_PASS_ATTR I operator-(I a, I b) { return {std::int32_t(std::uint32_t(a.v) - std::uint32_t(b.v))}; }
    friend SCANRAST_PASS_ATTR I operator|(I a, I b) { return {a.v | b.v}; }
    friend SCANRAST_PASS_ATTR I operator&(I a, I b) { return {a.v & b.v}; }
    friend SCANRAST_PASS_ATTR M operator>=(I a, I b) { return {a.v >= b.v}; }
    template <int S> I shl() const { return {std::int32_t(std::uint32_t(v) << S)}; }
    template <int S> I shr() const { return {v >> S}; }
};
// Out-of-range and NaN inputs give INT32_MIN, as the x86 conversions do, without UB.
inline std::int32_t scalar_to_int(float x, bool round) {
    if (!(x >= -2147483648.0f && x < 2147483648.0f)) return INT32_MIN;
    return std::int32_t(round ? std::nearbyint(x) : x);
}
inline I round_to_int(F a) { return {scalar_to_int(a.v, true)}; }
inline I min(I a, I b) { return {b.v < a.v ? b.v : a.v}; }
inline I max(I a, I b) { return {b.v > a.v ? b.v : a.v}; }
inline I truncate_to_int(F a) { return {scalar_to_int(a.v, false)}; }
inline F to_float(I a) { return {float(a.v)}; }
inline I as_int(F a) {
    std::int32_t i;
    std::memcpy(&i, &a.v, 4);
    return {i};
}
inline F as_float(I a) {
    float f;
    std::memcpy(&f, &a.v, 4);
    return {f};
}
SCANRAST_ROWS_INLINE I pack_rgba8(I r, I g, I b, I a) {
    const auto sat = [](std::int32_t c) { return std::uint32_t(c < 0 ? 0 : c > 255 ? 255 : c); };
    return {std::int32_t(sat(r.v) | sat(g.v) << 8 | sat(b.v) << 16 | sat(a.v) << 24)};
}
SCANRAST_ROWS_INLINE void store_records8(const F (&rows)[8], void* dst) {
    SCANRAST_UNROLL
    for (int r = 0; r < 8; ++r) std::memcpy(static_cast<char*>(dst) + 4 * r, &rows[r].v, 4);
}
struct D {
    double v;
    static D set1(double x) { return {x}; }
    static D load_float(const float* p) { return {double(*p)}; }
    static D load_int(const std::int32_t* p) { return {double(*p)}; }
    void store_float(float* p) const { *p = float(v); }
    void store_rounded(std::int32_t* p) const {
        *p = (v >= -2147483648.0 && v < 2147483648.0) ? std::int32_t(std::nearbyint(v)) : INT32_MIN;
    }
    friend SCANRAST_PASS_ATTR D operator+(D a, D b) { return {a.v + b.v}; }
    friend SCANRAST_PASS_ATTR D operator-(D a, D b) { return {a.v - b.v}; }
    friend SCANRAST_PASS_ATTR D operator*(D a, D b) { return {a.v * b.v}; }
    friend SCANRAST_PASS_ATTR D operator-(D a) { return {-a.v}; }
    friend SCANRAST_PASS_ATTR std::uint32_t operator<(D a, D b) { return a.v < b.v ? 1u : 0u; }
    friend SCANRAST_PASS_ATTR std::uint32_t operator>(D a, D b) { return a.v > b.v ? 1u : 0u; }
};
inline D min(D a, D b) { return {b.v < a.v ? b.v : a.v}; }
inline D max(D a, D b) { return {b.v > a.v ? b.v : a.v}; }
#endif

#if SCANRAST_PASS_WIDTH != 16
// `width` records of six 32-bit values: record i (at dst + 24 i bytes)
// holds lane i of rows[0..5].
SCANRAST_ROWS_INLINE void store_records6(const F (&rows)[6], void* dst) {
    const F zero = F::set1(0.0f);
    const F rows8[8] = {rows[0], rows[1], rows[2], rows[3], rows[4], rows[5], zero, zero};
    alignas(64) float records[8 * width];
    store_records8(rows8, records);
    SCANRAST_UNROLL
    for (int i = 0; i < width; ++i) std::memcpy(static_cast<char*>(dst) + 24 * i, records + 8 * i, 24);
}
// Lanes x, y, z of `width` consecutive 3-float records at p.
inline void load_vec3(const float* p, F& x, F& y, F& z) {
    alignas(64) float a[3][width];
    SCANRAST_UNROLL
    for (int i = 0; i < width; ++i) SCANRAST_UNROLL
    for (int c = 0; c < 3; ++c) a[c][i] = p[3 * i + c];
    x = F::load(a[0]), y = F::load(a[1]), z = F::load(a[2]);
}
#endif

// The lanes of v whose bit is set in `lanes`, in lane order, to out[0 ..
// popcount(lanes)); writes up to `width` words (out must have room for
// them). Returns how many it kept.
inline int compress_store(I v, std::uint32_t lanes, std::int32_t* out) {
#if SCANRAST_PASS_WIDTH == 16
    // A compress in registers and a plain store: a compressing store to
    // memory is microcoded on some processors.
    _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(__mmask16(lanes), v.v));
#else
    alignas(64) std::int32_t a[width];
    v.store(a);
    int n = 0;
    for (std::uint32_t m = lanes; m != 0; m &= m - 1) out[n++] = a[std::countr_zero(m)];
#endif
    return std::popcount(lanes);
}

// Lanes base[index[i]] and base[index[i] + 1], two neighbouring words of
// each record: with AVX-512 two gathers of 8 word pairs (half the elements
// of two word gathers, which cost per element) and a deinterleave.
inline void gather_pair(const std::int32_t* base, I index, I& first, I& second) {
#if SCANRAST_PASS_WIDTH == 16
    const __m512i lo = _mm512_i32gather_epi64(_mm512_castsi512_si256(index.v), base, 4);
    const __m512i hi = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(index.v, 1), base, 4);
    const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
    first = {_mm512_permutex2var_epi32(lo, even, hi)};
    second = {_mm512_permutex2var_epi32(lo, odd, hi)};
#else
    first = I::gather(base, index);
    second = I::gather(base + 1, index);
#endif
}

// Lanes a, b, c of `width` consecutive records of three int32 (index triples).
inline void load_int3(const std::int32_t* p, I& a, I& b, I& c) {
#if SCANRAST_PASS_WIDTH == 16
    F x, y, z;
    load_vec3(reinterpret_cast<const float*>(p), x, y, z);  // vector loads: any type may be read
    a = as_int(x), b = as_int(y), c = as_int(z);
#else
    alignas(64) std::int32_t t[3][width];
    SCANRAST_UNROLL
    for (int i = 0; i < width; ++i) SCANRAST_UNROLL
    for (int k = 0; k < 3; ++k) t[k][i] = p[3 * i + k];
    a = I::load(t[0]), b = I::load(t[1]), c = I::load(t[2]);
#endif
}

SCANRAST_ROWS_INLINE F clamp01(F a) { return min(max(a, F::set1(0.0f)), F::set1(1.0f)); }

// Opaque pixels: alpha 255.
SCANRAST_ROWS_INLINE I pack_rgba8(I r, I g, I b) { return pack_rgba8(r, g, b, I::set1(255)); }

// 1/a and 1/sqrt(a) to about 1e-7 (one Newton step on the hardware
// estimate), for normalising vectors and dividing colours, where that is
// ample; positions are divided exactly.
SCANRAST_ROWS_INLINE F rcp(F a) {
    const F r = rcp_estimate(a);
    return r * (F::set1(2.0f) - a * r);
}
SCANRAST_ROWS_INLINE F rsqrt(F a) {
    const F r = rsqrt_estimate(a);
    return F::set1(0.5f) * r * (F::set1(3.0f) - a * r * r);
}

// 2^x, x clamped to [-100, 127] (so that no result, nor a colour made from
// it, is subnormal: those are slow): the integer part goes to the exponent
// field, 2^f for f in [-0.5, 0.5] is a degree-6 polynomial.
inline F exp2(F x) {
    x = min(max(x, F::set1(-100.0f)), F::set1(127.0f));
    const I k = round_to_int(x);
    const F f = x - to_float(k);
    // Taylor coefficients of 2^f = e^(f ln 2), to f^6.
    F p = F::set1(1.5403530e-4f);
    p = fmadd(p, f, F::set1(1.3333558e-3f));
    p = fmadd(p, f, F::set1(9.6181291e-3f));
    p = fmadd(p, f, F::set1(5.5504109e-2f));
    p = fmadd(p, f, F::set1(2.4022651e-1f));
    p = fmadd(p, f, F::set1(6.9314718e-1f));
    p = fmadd(p, f, F::set1(1.0f));
    return as_float(as_int(p) + k.shl<23>());
}

// log2(x) for finite x > 0 (normal or not): exponent plus log2 of the
// mantissa m in [sqrt(1/2), sqrt(2)) from the series of atanh:
// log2(m) = 2/ln 2 (s + s^3/3 + s^5/5 + ...), s = (m - 1) / (m + 1).
inline F log2(F x) {
    // Scale subnormals up by 2^23 first.
    const M tiny = x < F::set1(1.17549435e-38f);
    x = select(tiny, x * F::set1(8388608.0f), x);
    const I bits = as_int(x);
    const I e = (bits.shr<23>() & I::set1(0xff)) - I::set1(127);
    F m = as_float((bits & I::set1(0x007fffff)) | I::set1(0x3f800000));  // [1, 2)
    const M big = m > F::set1(1.41421356f);
    m = select(big, m * F::set1(0.5f), m);
    const F ef = to_float(e) + select(big, F::set1(1.0f), F::set1(0.0f)) - select(tiny, F::set1(23.0f), F::set1(0.0f));
    const F s = (m - F::set1(1.0f)) / (m + F::set1(1.0f));
    const F s2 = s * s;
    F p = F::set1(2.0f / 11.0f);
    p = fmadd(p, s2, F::set1(2.0f / 9.0f));
    p = fmadd(p, s2, F::set1(2.0f / 7.0f));
    p = fmadd(p, s2, F::set1(2.0f / 5.0f));
    p = fmadd(p, s2, F::set1(2.0f / 3.0f));
    p = fmadd(p, s2, F::set1(2.0f));
    return fmadd(p * s, F::set1(1.44269504f), ef);
}

// x^y for x >= 0 and y >= 0 as the lighting equations use it: 0^y = 0 for
// y > 0 and x^0 = 1. Relative error bound: see pow_relative_error_bound.
inline F pow(F x, F y) {
    const M zero_x = x <= F::set1(0.0f);
    const F r = exp2(y * log2(select(zero_x, F::set1(1.0f), x)));
    const M zero_y = y == F::set1(0.0f);
    return select(zero_y, F::set1(1.0f), select(zero_x, F::set1(0.0f), r));
}

// For x in (0, 1] and 0 <= y <= 128: |pow(x, y) / x^y - 1| stays below
// this where x^y >= 1e-30, and pow(x, y) < 1e-30 where x^y is smaller (the
// log2 error times y plus the exp2 error); the tests hold pow to it.
inline constexpr float pow_relative_error_bound = 2e-5f;

}  // namespace scanrast::fast::SCANRAST_PASS_NS::simd

namespace scanrast::detail {

// The shared rules' integer operations for int32 lanes (see IntOps in
// detail/numeric.hpp), lane by lane as for a scalar.
template <> struct IntOps<fast::SCANRAST_PASS_NS::simd::I> {
    using I = fast::SCANRAST_PASS_NS::simd::I;
    using Mask = fast::SCANRAST_PASS_NS::simd::M;
    static I splat(std::int32_t c) noexcept { return I::set1(c); }
    static I min(I a, I b) noexcept { return fast::SCANRAST_PASS_NS::simd::min(a, b); }
    static I max(I a, I b) noexcept { return fast::SCANRAST_PASS_NS::simd::max(a, b); }
    template <int S> static I shr(I a) noexcept { return a.template shr<S>(); }
    static Mask ge(I a, I b) noexcept { return a >= b; }
    static Mask both(Mask a, Mask b) noexcept { return a & b; }
    static Mask either(Mask a, Mask b) noexcept { return a | b; }
    static I select(Mask m, I a, I b) noexcept {
        return fast::SCANRAST_PASS_NS::simd::as_int(fast::SCANRAST_PASS_NS::simd::select(
            m, fast::SCANRAST_PASS_NS::simd::as_float(a), fast::SCANRAST_PASS_NS::simd::as_float(b)));
    }
};

}  // namespace scanrast::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
