# scanrast_find_model_libraries(): looks quietly for the two libraries that
# <scanrast/io/model.hpp> uses and, when both are found, defines the
# imported target scanrast::model_libraries, which scanrast::io links.
# Nothing is defined when either is missing. Used by scanrast's own
# CMakeLists.txt and, installed next to it, by scanrastConfig.cmake.
#
#   tinyobjloader (Debian: libtinyobjloader-dev): target
#     tinyobjloader::tinyobjloader, the float build (not _double, whose
#     real_t is double and whose headers need TINYOBJLOADER_USE_DOUBLE).
#   TinyGLTF (Debian: libtinygltf-dev): target TinyGLTF::TinyGLTF. Its
#     library has the JSON parser (nlohmann-json) and stb_image compiled in,
#     so neither is needed to build against it: model.hpp includes only the
#     declarations of tiny_gltf.h (no TINYGLTF_IMPLEMENTATION anywhere), and
#     decodes images itself through OpenImageIO.
# Both libraries are compiled, so no translation unit of the consumer has to
# define an implementation macro.
function(scanrast_find_model_libraries)
  if(TARGET scanrast::model_libraries)
    return()
  endif()
  if(NOT TARGET tinyobjloader::tinyobjloader)
    find_package(tinyobjloader CONFIG QUIET)
  endif()
  if(NOT TARGET TinyGLTF::TinyGLTF)
    find_package(TinyGLTF CONFIG QUIET)
  endif()
  if(TARGET tinyobjloader::tinyobjloader AND TARGET TinyGLTF::TinyGLTF)
    add_library(scanrast::model_libraries INTERFACE IMPORTED)
    set_target_properties(scanrast::model_libraries PROPERTIES
      INTERFACE_LINK_LIBRARIES "tinyobjloader::tinyobjloader;TinyGLTF::TinyGLTF")
  endif()
endfunction()
