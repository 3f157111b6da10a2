// The fast path's binning in one pass's lanes: groups of simd::width
// triangles through assembly, the facing test and the pixel box, and the
// vertex chunks a task's triangles reach lit on first use.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {

// The lanes of `entries` set in `lanes`, in lane order, onto `list`.
inline void append_lanes(EntryList& list, simd::I entries, std::uint32_t lanes) {
    std::int32_t* end = reinterpret_cast<std::int32_t*>(list.end_with_room(std::size_t(simd::width)));
    list.grow(std::size_t(simd::compress_store(entries, lanes, end)));
}
// bin_mesh_triangle for the lanes set in `lanes`: triangles at + lane of
// the chunk, their pixel boxes [x0, x1) x [y0, y1), counter-clockwise
// where set in `ccw`. Each band's entries are compressed into its list in
// lane order.
SCANRAST_LANE_INLINE void bin_mesh_lanes(TriChunk& c, const PixelRect& scissor, simd::I x0, simd::I y0, simd::I x1,
                                         simd::I y1, std::uint32_t ccw, std::uint32_t lanes, std::size_t at,
                                         int bands) {
    using simd::I;
    using simd::M;
    constexpr int N = simd::width;
    const auto pick = [](M m, I a, I b) { return simd::as_int(simd::select(m, simd::as_float(a), simd::as_float(b))); };
    const I bx0 = simd::max(x0, I::set1(scissor.x0)), by0 = simd::max(y0, I::set1(scissor.y0));
    const I bx1 = simd::min(x1, I::set1(scissor.x1)), by1 = simd::min(y1, I::set1(scissor.y1));
    lanes &= (~(bx0 >= bx1) & ~(by0 >= by1)).bits();
    if (lanes == 0) return;
    const I w = x1 - x0, h = y1 - y0, zero = I::set1(0), four = I::set1(4), eight = I::set1(8);
    const I size = pick((eight >= w) & (eight >= h),
                        I::set1(std::int32_t(record_tiny)) | pick(four >= w, zero, I::set1(std::int32_t(record_wide))) |
                            pick(four >= h, zero, I::set1(std::int32_t(record_tall))),
                        zero);
    alignas(64) static constexpr std::int32_t lane_bit[16] = {1 << 0,  1 << 1,  1 << 2,  1 << 3, 1 << 4,  1 << 5,
                                                              1 << 6,  1 << 7,  1 << 8,  1 << 9, 1 << 10, 1 << 11,
                                                              1 << 12, 1 << 13, 1 << 14, 1 << 15};
    const M is_ccw = (I::set1(std::int32_t(ccw)) & I::load(lane_bit)) >= I::set1(1);
    const I slot = pick(is_ccw, I::set1(2 << 2), I::set1(1 << 2));  // the third vertex provoking
    const I entry = (I::set1(std::int32_t(at)) + I::ramp()).shl<8>() | slot | size | I::set1(std::int32_t(record_mesh));
    const I b0 = by0.shr<band_shift>(), b1 = simd::min((by1 - I::set1(1)).shr<band_shift>(), I::set1(bands - 1));
    alignas(64) std::int32_t first[N], last[N];
    b0.store(first), b1.store(last);
    int lo = bands, hi = -1;
    for (std::uint32_t m = lanes; m != 0; m &= m - 1) {
        const int k = std::countr_zero(m);
        lo = std::min(lo, first[k]), hi = std::max(hi, last[k]);
    }
    for (int b = lo; b <= hi; ++b) {
        const std::uint32_t in = lanes & ((I::set1(b) >= b0) & (b1 >= I::set1(b))).bits();
        if (in != 0) append_lanes(c.bins[std::size_t(b)], entry, in);
    }
}

// The lanes whose triangle has a box of at most 4 x 4 pixels (x0, y0, w,
// h) and covers none of its pixel centres: a fifth of the visible triangles
// of a dense mesh, which need no record and no rasterizer. Every pixel is
// tested with the rasterizer's exact edge functions and fill rule, one
// triangle per lane, in 32 bits: such a box means an extent below 5
// pixels, so every product is below 2^22.
SCANRAST_LANE_INLINE std::uint32_t covers_no_pixel(simd::I xa, simd::I ya, simd::I xb, simd::I yb, simd::I xc,
                                                   simd::I yc, simd::I x0, simd::I y0, simd::I w, simd::I h) {
    using simd::I;
    using simd::M;
    const I zero = I::set1(0), four = I::set1(4);
    const M small = (four >= w) & (four >= h);
    if (!small.any()) return 0;
    // Counter-clockwise: a clockwise triangle's second and third vertex
    // swapped, as its record has them.
    const M cw = ~(signed_area2(xa, ya, xb, yb, xc, yc) >= zero);
    const auto pick = [](M m, I a, I b) { return simd::as_int(simd::select(m, simd::as_float(a), simd::as_float(b))); };
    const I x[3] = {xa, pick(cw, xc, xb), pick(cw, xb, xc)}, y[3] = {ya, pick(cw, yc, yb), pick(cw, yb, yc)};
    const I masks = tile_coverage(lane_edges(x, y, x0.shl<subpixel_bits>(), y0.shl<subpixel_bits>()), w, h, small);
    return (small & (zero >= masks)).bits();
}

// Bins triangles [c.begin, c.end) of the chunk's draw; `any_code`: the or
// of the outcodes of every vertex they index (0: none needs clipping).
inline void bin_chunk(TriChunk& c, const PixelRect& scissor, int bands, std::uint32_t any_code) {
    const FastDraw& d = *c.draw;
    const VertexArrays& va = d.vertices;
    const PackedVertex* vp = va.v.data();
    const std::uint32_t* idx = d.indices;
    const CullMode cull = d.cull;  // in locals: the bins written below could alias the draw
    const FrontFace front = d.front_face;
    const std::size_t vertex_count = d.vertex_count;
    // Counted in locals: the records and bins written below could alias c.stats.
    std::uint64_t non_finite = 0, outside = 0, degenerate = 0, culled = 0, rasterized = 0;
    // One triangle; false at an index out of range (binning stops there).
    const auto one = [&](std::size_t t) {
        std::uint32_t i[3] = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
        if (i[0] >= vertex_count || i[1] >= vertex_count || i[2] >= vertex_count) {
            // Checked here, where the indices are read anyway; flush() throws before any pixel changes.
            c.bad_index = 3 * t + (i[0] >= vertex_count ? 0 : i[1] >= vertex_count ? 1 : 2);
            return false;
        }
        const PackedVertex &v0 = vp[i[0]], &v1 = vp[i[1]], &v2 = vp[i[2]];
        const std::uint32_t any = v0.code | v1.code | v2.code;
        if (any != 0) {
            if (any & outcode_non_finite) {
                ++non_finite;
                return true;
            }
            if ((v0.code & v1.code & v2.code) != 0) {
                ++outside;
                return true;
            }
            const std::uint32_t crossing = any & clip_planes_mask;
            if (crossing != 0) {
                ++c.stats.clipped;
                clip_and_bin(c, scissor, i, crossing, bands, std::uint32_t(t));
                return true;
            }
        }
        // The facing test first, here: most triangles of a closed mesh stop at it.
        const std::int64_t area = signed_area2<std::int64_t>(v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);
        if (area == 0) {
            ++degenerate;
            return true;
        }
        if (!cull_keeps(cull, front, area > 0, area < 0)) {
            ++culled;
            return true;
        }
        bin_mesh_triangle(c, scissor, pixel_box(v0, v1, v2), t - c.begin, area > 0, bands);  // its facing is settled
        ++rasterized;
        return true;
    };
    std::size_t t = c.begin;
    // Groups of simd::width triangles: indices, the vertices' x, y and
    // outcodes gathered, the facing test exact in int32 lanes (small
    // triangles) or double lanes (snapped coordinates within the guard band
    // are below 2^24 in magnitude, so the products are below 2^50). Culled
    // and degenerate triangles stop there, and tiny ones that cover no pixel
    // centre; the rest are binned in order, those with an outcode one by one.
    constexpr int N = simd::width, DW = simd::double_width;
    if (N >= 4 && vertex_count <= (std::size_t(1) << 28)) {  // index x 6 fits int32
        using simd::I;
        const auto* words = reinterpret_cast<const std::int32_t*>(vp);  // PackedVertex: 6 words
        const I count = I::set1(std::int32_t(vertex_count)), zero = I::set1(0);
        for (; t + std::size_t(N) <= c.end; t += std::size_t(N)) {
            I ia, ib, ic;
            simd::load_int3(reinterpret_cast<const std::int32_t*>(idx + 3 * t), ia, ib, ic);
            // Indices of 2^31 and above read as negative here.
            const simd::M in_range =
                (ia >= zero) & ~(ia >= count) & (ib >= zero) & ~(ib >= count) & (ic >= zero) & ~(ic >= count);
            if (!in_range.all()) break;  // the rest one by one, which finds the index and stops
            const I ka = (ia + ia.shl<1>()).shl<1>(), kb = (ib + ib.shl<1>()).shl<1>(),
                    kc = (ic + ic.shl<1>()).shl<1>();
            alignas(64) std::int32_t x[3][N], y[3][N], box[4][N];
            I xa, xb, xc, ya, yb, yc;
            simd::gather_pair(words, ka, xa, ya), simd::gather_pair(words, kb, xb, yb),
                simd::gather_pair(words, kc, xc, yc);
            xa.store(x[0]), xb.store(x[1]), xc.store(x[2]);
            ya.store(y[0]), yb.store(y[1]), yc.store(y[2]);
            // The outcodes (the high half of word 5) only when some vertex has one.
            // (Not as a select of zero or the gathered codes, then compared:
            // GCC 12 at -O3 left the AVX-512 mask of that compare with
            // garbage in its high bits, and every count went wrong.)
            const std::uint32_t special =
                any_code == 0
                    ? 0u
                    : ((I::gather(words + 5, ka) | I::gather(words + 5, kb) | I::gather(words + 5, kc)).shr<16>() >=
                       I::set1(1))
                          .bits();
            std::uint32_t pos = 0, neg = 0;
            // In 32-bit lanes when every difference is below 2^15 (the products
            // are then below 2^30), else in double lanes.
            const I dx1 = xb - xa, dy1 = yb - ya, dx2 = xc - xa, dy2 = yc - ya;
            const I lim = I::set1(32767), neg_lim = I::set1(-32767);
            const simd::M small = (dx1 >= neg_lim) & (lim >= dx1) & (dy1 >= neg_lim) & (lim >= dy1) & (dx2 >= neg_lim) &
                                  (lim >= dx2) & (dy2 >= neg_lim) & (lim >= dy2);
            if (small.all()) {
                const I area = signed_area2(xa, ya, xb, yb, xc, yc);
                pos = (area >= I::set1(1)).bits();
                neg = (I::set1(-1) >= area).bits();
            } else {
                SCANRAST_UNROLL
                for (int h = 0; h < N; h += DW) {
                    using simd::D;
                    const D area = signed_area2(D::load_int(x[0] + h), D::load_int(y[0] + h), D::load_int(x[1] + h),
                                                D::load_int(y[1] + h), D::load_int(x[2] + h), D::load_int(y[2] + h));
                    pos |= (area > D::set1(0.0)) << h;
                    neg |= (area < D::set1(0.0)) << h;
                }
            }
            const std::uint32_t lanes = N >= 32 ? ~0u : (1u << N) - 1u, plain = lanes & ~special;
            const std::uint32_t nonzero = (pos | neg) & plain;
            std::uint32_t visible = cull_keeps(cull, front, pos, neg) & plain;
            degenerate += unsigned(std::popcount(plain & ~nonzero));
            culled += unsigned(std::popcount(nonzero & ~visible));
            rasterized += unsigned(std::popcount(visible));
            if (visible != 0) {  // the pixel box of each
                const auto [x0, y0, x1, y1] = pixel_bounds(xa, ya, xb, yb, xc, yc);
                const std::uint32_t kept = visible & ~covers_no_pixel(xa, ya, xb, yb, xc, yc, x0, y0, x1 - x0, y1 - y0);
                if (special == 0) {  // all in lanes
                    bin_mesh_lanes(c, scissor, x0, y0, x1, y1, pos, kept, t - c.begin, bands);
                    continue;
                }
                x0.store(box[0]), y0.store(box[1]), x1.store(box[2]), y1.store(box[3]);
                visible = kept;
            }
            // In lane order, so that clipped triangles' records stay in submission order.
            for (std::uint32_t b = visible | special; b != 0; b &= b - 1) {
                const int k = std::countr_zero(b);
                if (special >> k & 1u)
                    one(t + std::size_t(k));  // its indices are in range
                else
                    bin_mesh_triangle(c, scissor, {box[0][k], box[1][k], box[2][k], box[3][k]},
                                      t + std::size_t(k) - c.begin, (pos >> k & 1u) != 0, bands);
            }
        }
    }
    for (; t < c.end; ++t)
        if (!one(t)) break;
    c.stats.triangles_in += t - c.begin;
    c.stats.dropped_non_finite += non_finite;
    c.stats.outside += outside;
    c.stats.degenerate += degenerate;
    c.stats.culled += culled;
    c.stats.rasterized += rasterized;
}

// Lights the vertex chunks of a large draw that triangles [begin, end)
// index and no task has claimed, then waits for those other tasks are
// lighting; returns the or of their outcodes. Two tasks over the same
// chunks share them out, whatever order the indices come in.
inline std::uint32_t light_indexed(FastDraw& d, std::size_t begin, std::size_t end) {
    const std::uint32_t* idx = d.indices;
    const std::size_t n = d.vertex_count;
    std::uint32_t lo = UINT32_MAX, hi = 0;
    std::size_t k = 3 * begin;
    {
        // In lanes (GCC vectorizes the plain loop at -O3 only): unsigned order
        // is the signed order of the values with their top bit flipped.
        using simd::I;
        constexpr int N = simd::width;
        const I flip = I::set1(INT32_MIN);
        I vlo = I::set1(INT32_MAX), vhi = I::set1(INT32_MIN);
        for (; k + std::size_t(N) <= 3 * end; k += std::size_t(N)) {
            const I v = I::load(reinterpret_cast<const std::int32_t*>(idx + k)) + flip;
            vlo = simd::min(vlo, v), vhi = simd::max(vhi, v);
        }
        alignas(64) std::int32_t a[N], b[N];
        vlo.store(a), vhi.store(b);
        for (int j = 0; j < N; ++j) {
            lo = std::min(lo, std::uint32_t(a[j]) ^ 0x80000000u);
            hi = std::max(hi, std::uint32_t(b[j]) ^ 0x80000000u);
        }
    }
    for (; k < 3 * end; ++k) {
        lo = std::min(lo, idx[k]);
        hi = std::max(hi, idx[k]);
    }
    if (lo >= n) return 0;  // binning stops at the first triangle, its index out of range
    const std::size_t c0 = lo / vertex_chunk, c1 = std::min<std::size_t>(hi, n - 1) / vertex_chunk;
    for (std::size_t c = c0; c <= c1; ++c) {
        std::uint32_t unlit = 0;
        if (d.lit.state[c].load(std::memory_order_relaxed) == 0 &&
            d.lit.state[c].compare_exchange_strong(unlit, 1, std::memory_order_acquire)) {
            d.lit.code[c] = vertex_stage(d, c * vertex_chunk, std::min(n, (c + 1) * vertex_chunk));
            d.lit.state[c].store(2, std::memory_order_release);
        }
    }
    std::uint32_t code = 0;
    for (std::size_t c = c0; c <= c1; ++c) {
        for (int spins = 0; d.lit.state[c].load(std::memory_order_acquire) != 2; ++spins)
            if (spins < 4096)
                spin_pause();
            else
                std::this_thread::yield();  // more threads than cores: let the one lighting it run
        code |= d.lit.code[c];
    }
    return code;
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
