// One pass of <scanrast/program_passes.hpp>: the user's program header
// (SCANRAST_PROGRAM_FILE) compiled in namespace scanrast_programs::<pass>,
// inside the pass's target region, so that its functions get the pass's
// instruction set. No include guard.
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast_programs::SCANRAST_PASS_NS {
// The pass's lane functions, for the program's unqualified calls that
// argument-dependent lookup does not reach (on float arguments, say).
using namespace scanrast::fast::SCANRAST_PASS_NS::simd;
using namespace scanrast::fast::SCANRAST_PASS_NS::lanes;
#include SCANRAST_PROGRAM_FILE
}  // namespace scanrast_programs::SCANRAST_PASS_NS
