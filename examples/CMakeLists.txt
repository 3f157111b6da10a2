# Every examples/NN_name.cpp is one executable named NN_name; gallery.cpp, if
# present, is the executable "gallery".
file(GLOB SCANRAST_EXAMPLE_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp")
list(SORT SCANRAST_EXAMPLE_SOURCES)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/gallery.cpp")
  list(APPEND SCANRAST_EXAMPLE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/gallery.cpp")
endif()

if(NOT SCANRAST_EXAMPLE_SOURCES)
  return()
endif()

set(_scanrast_numbered_examples)
foreach(source IN LISTS SCANRAST_EXAMPLE_SOURCES)
  get_filename_component(name "${source}" NAME_WLE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE
    scanrast::io
    scanrast_warnings)
  # User programs (programs/*.hpp) are included by scanrast's own header, so
  # this directory is on the include path.
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT name STREQUAL "gallery")
    list(APPEND _scanrast_numbered_examples ${name})
  endif()
endforeach()

# The gallery runs the numbered examples found next to it, so building it
# builds them all.
if(TARGET gallery AND _scanrast_numbered_examples)
  add_dependencies(gallery ${_scanrast_numbered_examples})
endif()

# Every example checks what its picture shows and exits non-zero when a check
# fails: each is a test, writing its pictures into the build tree. The gallery
# test runs them all again, into its own directory, and makes the contact sheet.
if(SCANRAST_BUILD_TESTS)
  foreach(name IN LISTS _scanrast_numbered_examples)
    add_test(NAME example_${name}
      COMMAND ${name} "${CMAKE_CURRENT_BINARY_DIR}/out/examples")
    set_tests_properties(example_${name} PROPERTIES LABELS "example")
  endforeach()
  if(TARGET gallery)
    add_test(NAME example_gallery
      COMMAND gallery "${CMAKE_CURRENT_BINARY_DIR}/out/gallery")
    set_tests_properties(example_gallery PROPERTIES LABELS "example")
  endif()
endif()
