#pragma once
// scanrast: a software rasterizer for lit triangle meshes, written as an
// explicit model of the classic raster pipeline. This header brings in
// everything but image file I/O (scanrast/io/image.hpp).

#include "detail/config.hpp"
#if SCANRAST_CXX20
#include "blend.hpp"
#include "clip.hpp"
#include "error.hpp"
#include "fast/renderer.hpp"
#include "framebuffer.hpp"
#include "light.hpp"
#include "lighting.hpp"
#include "material.hpp"
#include "mesh.hpp"
#include "pipeline.hpp"
#include "program.hpp"
#include "raster.hpp"
#include "reference.hpp"
#include "scenes.hpp"
#include "setup.hpp"
#include "shading.hpp"
#include "state.hpp"
#include "texture.hpp"
#include "vertex.hpp"
#endif  // SCANRAST_CXX20
