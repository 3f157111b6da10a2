// The fast path's own code, compiled once for scanrast's own programs
// (tests, examples, tools, benchmarks), which are built with
// SCANRAST_EXTERN_FAST_PATH=1: see SCANRAST_EXTERN_FAST_PATH in
// include/scanrast/fast/targets.hpp.
#define SCANRAST_FAST_PATH_INSTANCE 1
#include <scanrast/scanrast.hpp>
