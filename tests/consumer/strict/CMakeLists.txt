# Compiles, through add_subdirectory (so that scanrast's include directory is a
# plain -I, not a system one), every public header on its own and the README's
# "Using it" example and its user program with strict warnings as errors. The example is extracted
# from README.md at configure time: its #include lines first, the rest as the
# body of main().
cmake_minimum_required(VERSION 3.20)
project(scanrast_consumer_strict LANGUAGES CXX)

set(SCANRAST_SOURCE_DIR "" CACHE PATH "scanrast source tree")
if(NOT EXISTS "${SCANRAST_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "SCANRAST_SOURCE_DIR='${SCANRAST_SOURCE_DIR}' is not a scanrast source tree")
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_subdirectory("${SCANRAST_SOURCE_DIR}" scanrast)
if(NOT TARGET scanrast::io)
  message(FATAL_ERROR "scanrast::io is not defined (is OpenImageIO installed?)")
endif()

set(strict_flags -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Werror)

# One translation unit per header.
set(include_dir "${SCANRAST_SOURCE_DIR}/include")
file(GLOB_RECURSE headers RELATIVE "${include_dir}" "${include_dir}/scanrast/*.hpp")
# Not headers to include alone: the fast path's per-pass bodies, program files (compiled per pass)
# and the pass loops that compile them.
list(FILTER headers EXCLUDE REGEX "scanrast/fast/pass/|scanrast/programs/|(foreach_pass|program_passes)\\.hpp$")
list(SORT headers)
set(core_sources)
set(io_sources)
foreach(header IN LISTS headers)
  string(REGEX REPLACE "\\.hpp$" ".cpp" source "${CMAKE_CURRENT_BINARY_DIR}/headers/${header}")
  file(WRITE "${source}" "#include <${header}>\n")
  get_target_property(_scanrast_models scanrast::io SCANRAST_MODELS)
  if(header STREQUAL "scanrast/io/model.hpp" AND NOT _scanrast_models)
    continue()  # scanrast::io without the model loader's libraries
  endif()
  if(header MATCHES "^scanrast/io/")
    list(APPEND io_sources "${source}")
  else()
    list(APPEND core_sources "${source}")
  endif()
endforeach()
add_library(strict_headers OBJECT ${core_sources})
target_link_libraries(strict_headers PRIVATE scanrast::scanrast)
add_library(strict_io_headers OBJECT ${io_sources})
target_link_libraries(strict_io_headers PRIVATE scanrast::io)

# The README's example.
file(READ "${SCANRAST_SOURCE_DIR}/README.md" readme)
string(FIND "${readme}" "\n## Using it" at)
if(at GREATER_EQUAL 0)
  string(SUBSTRING "${readme}" ${at} -1 readme)
  string(FIND "${readme}" "```cpp\n" at)
endif()
if(at LESS 0)
  message(FATAL_ERROR "README.md has no ```cpp block in a section '## Using it'")
endif()
math(EXPR at "${at} + 7")
string(SUBSTRING "${readme}" ${at} -1 readme)
string(FIND "${readme}" "```" end)
string(SUBSTRING "${readme}" 0 ${end} snippet)
# The #include lines have no semicolons, so a list of them is safe; the rest
# stays one string.
string(REGEX MATCHALL "#include[^\n]*" includes "${snippet}")
list(JOIN includes "\n" includes)
string(REGEX REPLACE "#include[^\n]*\n" "" body "${snippet}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp"
"// Generated from README.md's \"Using it\" section.
${includes}

int main() {
${body}
    return s.fragments_passed > 0 ? 0 : 1;
}
")
add_executable(readme_example "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp")
target_link_libraries(readme_example PRIVATE scanrast::io)
set_target_properties(readme_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<1:${CMAKE_BINARY_DIR}/bin>")

# The README's user program (its "User programs" section: the program's
# header, then the source file that compiles and draws it), with the header's
# directory on the include path as that section asks.
file(READ "${SCANRAST_SOURCE_DIR}/README.md" readme)
string(FIND "${readme}" "\n## User programs" at)
if(at LESS 0)
  message(FATAL_ERROR "README.md has no section '## User programs'")
endif()
string(SUBSTRING "${readme}" ${at} -1 readme)
set(program_files stripes_program.hpp program_example.cpp)
foreach(file IN LISTS program_files)
  string(FIND "${readme}" "```cpp\n" at)
  if(at LESS 0)
    message(FATAL_ERROR "README.md's 'User programs' has fewer than two ```cpp blocks")
  endif()
  math(EXPR at "${at} + 7")
  string(SUBSTRING "${readme}" ${at} -1 readme)
  string(FIND "${readme}" "```" end)
  string(SUBSTRING "${readme}" 0 ${end} snippet)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/program_example/${file}" "${snippet}")
  string(SUBSTRING "${readme}" ${end} -1 readme)
endforeach()
add_executable(readme_program "${CMAKE_CURRENT_BINARY_DIR}/program_example/program_example.cpp")
target_include_directories(readme_program PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/program_example")
target_link_libraries(readme_program PRIVATE scanrast::scanrast)
set_target_properties(readme_program PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<1:${CMAKE_BINARY_DIR}/bin>")

foreach(target IN ITEMS strict_headers strict_io_headers readme_example readme_program)
  target_compile_options(${target} PRIVATE ${strict_flags})
endforeach()
