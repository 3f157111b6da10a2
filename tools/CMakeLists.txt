# The scanrast command-line tool (target scanrast_tool, executable "scanrast").
if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/scanrast.cpp")
  return()
endif()

find_package(CLI11 CONFIG REQUIRED)

add_executable(scanrast_tool scanrast.cpp)
# With the scalar pass too: `SCANRAST_SIMD_WIDTH=1 scanrast bench` times it, and the tests run the command at every width.
set_target_properties(scanrast_tool PROPERTIES OUTPUT_NAME scanrast SCANRAST_SCALAR_PASS ON)
target_link_libraries(scanrast_tool PRIVATE
  scanrast::io
  scanrast_warnings
  CLI11::CLI11)
if(SCANRAST_INSTALL)
  install(TARGETS scanrast_tool RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()

# Hashes of every standard scene's colour and depth (smooth, flat, per-pixel
# Phong; 1 and 2 threads): a refactoring must leave its output unchanged.
add_executable(scanrast_image_hashes image_hashes.cpp)
target_link_libraries(scanrast_image_hashes PRIVATE scanrast::scanrast scanrast_warnings)
set_target_properties(scanrast_image_hashes PROPERTIES SCANRAST_SCALAR_PASS ON)  # every width: SCANRAST_SIMD_WIDTH=1 too
