# The consumer executable, shared by the find_package, add_subdirectory and
# fetchcontent projects (included after scanrast is made available), one of:
#   scanrast_consumer_io  common/write_png.cpp, linking scanrast::io: draws a
#                         sphere, writes a PNG and reads it back (CONSUMER_IO);
#   scanrast_consumer     main.cpp, linking scanrast::scanrast only.
# CONSUMER_EXPECT_NO_IO: scanrast::io must not be defined.
# No CMAKE_CXX_STANDARD here on purpose: C++20 must come from scanrast::scanrast.
option(CONSUMER_IO "Build the scanrast::io consumer (else the scanrast::scanrast one)" ON)
option(CONSUMER_EXPECT_NO_IO "scanrast::io must be absent (OpenImageIO hidden)" OFF)

if(NOT TARGET scanrast::scanrast)
  message(FATAL_ERROR "scanrast::scanrast is not defined")
endif()
if(CONSUMER_EXPECT_NO_IO AND TARGET scanrast::io)
  message(FATAL_ERROR "scanrast::io is defined although OpenImageIO was hidden")
endif()

if(CONSUMER_IO)
  if(NOT TARGET scanrast::io)
    message(FATAL_ERROR "scanrast::io is not defined (is OpenImageIO installed?)")
  endif()
  add_executable(scanrast_consumer_io "${CMAKE_CURRENT_LIST_DIR}/write_png.cpp")
  target_link_libraries(scanrast_consumer_io PRIVATE scanrast::io)
  # Its program's header is included from scanrast's program_passes.hpp: on the include path.
  target_include_directories(scanrast_consumer_io PRIVATE "${CMAKE_CURRENT_LIST_DIR}")
  set(consumer scanrast_consumer_io)
else()
  add_executable(scanrast_consumer main.cpp)
  target_link_libraries(scanrast_consumer PRIVATE scanrast::scanrast)
  # One pass only (SCANRAST_DISPATCH=0, see scanrast/fast/targets.hpp), for a third of the compile: this one
  # checks how scanrast is fetched and linked; scanrast_consumer_io checks that a default build runs the
  # CPU's widest pass.
  target_compile_definitions(scanrast_consumer PRIVATE SCANRAST_DISPATCH=0)
  set(consumer scanrast_consumer)
endif()
set_target_properties(${consumer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<1:${CMAKE_BINARY_DIR}/bin>")
