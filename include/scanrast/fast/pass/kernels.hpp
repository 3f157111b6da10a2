// The whole fast path of one pass (see fast/foreach_pass.hpp) and its
// table of entry points, which the Renderer calls once per task (a chunk
// of vertices or triangles, a band), never per triangle or pixel.
// No include guard: compiled once per pass.

#include "lanes.hpp"
#include "vec.hpp"
#include "vertex.hpp"
#include "raster.hpp"
#include "group.hpp"
#include "bin.hpp"
#include "band.hpp"
#include "program.hpp"
#include "texture.hpp"

namespace scanrast::fast::SCANRAST_PASS_NS {
inline constexpr Kernels kernels{simd::width, simd::name, &vertex_stage, &light_indexed, &bin_chunk, &draw_band};
}  // namespace scanrast::fast::SCANRAST_PASS_NS
