find_package(doctest CONFIG REQUIRED)

# ---------------------------------------------------------------------------
# Unit tests: every tests/*_test.cpp is one doctest executable of that name,
# every tests/fast/*_test.cpp (the tests of include/scanrast/fast/) one named
# fast_NAME. Shared helpers are in tests/support/ ("support/NAME.hpp").
# ---------------------------------------------------------------------------
add_library(scanrast_doctest_main STATIC doctest_main.cpp)
target_link_libraries(scanrast_doctest_main PUBLIC doctest::doctest)
target_compile_features(scanrast_doctest_main PUBLIC cxx_std_20)

file(GLOB SCANRAST_TEST_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/fast/*_test.cpp")
list(SORT SCANRAST_TEST_SOURCES)
# model_test needs the model loader (tinyobjloader, TinyGLTF), nlohmann-json
# (it reads the glTF files' JSON itself) and Debian's assimp-testmodels.
find_package(nlohmann_json CONFIG QUIET)
if(NOT TARGET scanrast::model_libraries OR NOT TARGET nlohmann_json::nlohmann_json OR
   NOT EXISTS "/usr/share/assimp/models/OBJ/spider.obj")
  list(FILTER SCANRAST_TEST_SOURCES EXCLUDE REGEX "/model_test\\.cpp$")
  message(STATUS "scanrast: not building model_test (needs tinyobjloader, TinyGLTF, nlohmann_json and "
    "assimp-testmodels' files in /usr/share/assimp/models)")
endif()

foreach(source IN LISTS SCANRAST_TEST_SOURCES)
  get_filename_component(name "${source}" NAME_WLE)
  get_filename_component(directory "${source}" DIRECTORY)
  if(NOT directory STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    get_filename_component(prefix "${directory}" NAME)
    set(name "${prefix}_${name}")
  endif()
  add_executable(${name} "${source}")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE
    scanrast::io
    scanrast_warnings
    scanrast_doctest_main
    doctest::doctest)
  target_compile_definitions(${name} PRIVATE
    SCANRAST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(TARGET scanrast_tool)
    target_compile_definitions(${name} PRIVATE
      SCANRAST_TOOL="$<TARGET_FILE:scanrast_tool>")
    add_dependencies(${name} scanrast_tool)
  endif()
  # The suite runs at every width (scripts/test, SCANRAST_SIMD_WIDTH), scalar included.
  set_target_properties(${name} PROPERTIES SCANRAST_SCALAR_PASS ON)
  add_test(NAME ${name} COMMAND ${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(${name} PROPERTIES LABELS "unit")
endforeach()
if(TARGET model_test)
  target_link_libraries(model_test PRIVATE nlohmann_json::nlohmann_json)
endif()
# Every pass compiles here, those this machine cannot run included.
set_target_properties(fast_dispatch_test PROPERTIES SCANRAST_EVERY_PASS ON SCANRAST_INLINE_FAST_PATH ON)

# ---------------------------------------------------------------------------
# The lane tests (fast_lanes_test, rules_test) call one pass's lane functions
# directly: the one compiled for the build's flags (SSE2 by default). They are
# built again for each other width, with the flags of that width and one pass
# only: scalar always, AVX2 and AVX-512 when this machine runs them (the test
# binary itself is compiled for them). The rest of the suite reaches every
# width through the run-time choice (SCANRAST_SIMD_WIDTH in the environment).
# ---------------------------------------------------------------------------
set(_scanrast_lane_widths)
if(SCANRAST_SIMD_WIDTH STREQUAL "" AND NOT SCANRAST_NATIVE AND NOT MSVC)
  list(APPEND _scanrast_lane_widths "1:-DSCANRAST_SIMD_WIDTH=1")
  scanrast_cpu_has_avx2(_avx2)
  scanrast_cpu_has_avx512(_avx512)
  if(_avx2)
    list(APPEND _scanrast_lane_widths "8:-mavx2|-mfma|-mbmi|-mbmi2|-mpopcnt|-DSCANRAST_DISPATCH=0")
  endif()
  if(_avx512)
    list(APPEND _scanrast_lane_widths
      "16:-mavx512f|-mavx512bw|-mavx512dq|-mavx512vl|-mavx512cd|-mavx2|-mfma|-mbmi|-mbmi2|-mpopcnt|-DSCANRAST_DISPATCH=0")
  endif()
endif()
foreach(_lane_test IN ITEMS fast_lanes_test rules_test)
  foreach(_entry IN LISTS _scanrast_lane_widths)
    string(REGEX REPLACE ":.*" "" _w "${_entry}")
    string(REGEX REPLACE "^[0-9]+:" "" _flags "${_entry}")
    string(REPLACE "|" ";" _flags "${_flags}")
    set(_name ${_lane_test}_w${_w})
    get_target_property(_sources ${_lane_test} SOURCES)
    add_executable(${_name} ${_sources})
    target_include_directories(${_name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(${_name} PRIVATE scanrast::scanrast scanrast_warnings scanrast_doctest_main doctest::doctest)
    target_compile_options(${_name} PRIVATE ${_flags})
    set_target_properties(${_name} PROPERTIES SCANRAST_INLINE_FAST_PATH ON)  # one pass, its own flags
    add_test(NAME ${_name} COMMAND ${_name} WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
    set_tests_properties(${_name} PROPERTIES LABELS "unit")
  endforeach()
endforeach()

# ---------------------------------------------------------------------------
# Header self-containment: one generated translation unit per public header,
# including that header (twice, to exercise the include guard) and nothing
# else. Headers under io/ may use OpenImageIO; the others may not.
# ---------------------------------------------------------------------------
set(_scanrast_include_dir "${PROJECT_SOURCE_DIR}/include")
file(GLOB SCANRAST_CORE_HEADERS CONFIGURE_DEPENDS
  RELATIVE "${_scanrast_include_dir}"
  "${_scanrast_include_dir}/scanrast/*.hpp"
  "${_scanrast_include_dir}/scanrast/detail/*.hpp"
  "${_scanrast_include_dir}/scanrast/fast/*.hpp")
file(GLOB SCANRAST_IO_HEADERS CONFIGURE_DEPENDS
  RELATIVE "${_scanrast_include_dir}"
  "${_scanrast_include_dir}/scanrast/io/*.hpp")
# foreach_pass.hpp and program_passes.hpp are headers to include with their macros defined.
list(FILTER SCANRAST_CORE_HEADERS EXCLUDE REGEX "(foreach_pass|program_passes)\\.hpp$")
list(SORT SCANRAST_CORE_HEADERS)
list(SORT SCANRAST_IO_HEADERS)
if(NOT TARGET scanrast::model_libraries)  # scanrast::io without the model loader's libraries
  list(FILTER SCANRAST_IO_HEADERS EXCLUDE REGEX "scanrast/io/model\\.hpp$")
endif()

function(scanrast_header_check_sources out_var)
  set(sources)
  foreach(header IN LISTS ARGN)
    string(REGEX REPLACE "\\.hpp$" ".cpp" generated "${header}")
    set(generated "${CMAKE_CURRENT_BINARY_DIR}/header_check/${generated}")
    set(SCANRAST_CHECKED_HEADER "${header}")
    file(CONFIGURE OUTPUT "${generated}" CONTENT
"// Generated by tests/CMakeLists.txt: <@SCANRAST_CHECKED_HEADER@> must compile on its own.
#include <@SCANRAST_CHECKED_HEADER@>
#include <@SCANRAST_CHECKED_HEADER@>
" @ONLY)
    list(APPEND sources "${generated}")
  endforeach()
  set(${out_var} "${sources}" PARENT_SCOPE)
endfunction()

scanrast_header_check_sources(_core_checks ${SCANRAST_CORE_HEADERS})
scanrast_header_check_sources(_io_checks ${SCANRAST_IO_HEADERS})

if(SCANRAST_HEADER_CHECKS AND (_core_checks OR _io_checks))
  # A compile check: unoptimised, so that each header costs its parsing and
  # instantiation only (the strict consumer checks warnings at -O0 and -O2).
  set(_no_optimisation "$<$<CXX_COMPILER_ID:GNU,Clang>:-O0>")
  if(_core_checks)
    add_library(scanrast_header_check OBJECT ${_core_checks})
    target_link_libraries(scanrast_header_check PRIVATE scanrast::scanrast scanrast_warnings)
    target_compile_options(scanrast_header_check PRIVATE ${_no_optimisation})
    set_target_properties(scanrast_header_check PROPERTIES SCANRAST_INLINE_FAST_PATH ON)  # as consumers include them
  else()
    add_custom_target(scanrast_header_check ALL)
  endif()
  if(_io_checks)
    add_library(scanrast_header_check_io OBJECT ${_io_checks})
    target_link_libraries(scanrast_header_check_io PRIVATE
      scanrast::io scanrast_warnings)
    target_compile_options(scanrast_header_check_io PRIVATE ${_no_optimisation})
    set_target_properties(scanrast_header_check_io PROPERTIES SCANRAST_INLINE_FAST_PATH ON)
    add_dependencies(scanrast_header_check scanrast_header_check_io)
  endif()
  add_test(NAME header_self_contained
    COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}"
            --target scanrast_header_check --config $<CONFIG>)
  set_tests_properties(header_self_contained PROPERTIES LABELS "headers")
endif()

# ---------------------------------------------------------------------------
# Consumer tests (label "consumer"; SCANRAST_CONSUMER_TESTS, scripts/test runs
# them in one configuration): scanrast used through find_package (after
# installing this build tree), add_subdirectory and FetchContent, installed
# with only GLM (minimal), strict warnings with g++ and clang++ (strict_*), and
# a C++17 compiler (cxx17). See consumer/run.cmake.
# ---------------------------------------------------------------------------
if(NOT SCANRAST_CONSUMER_TESTS)
  return()
endif()
get_property(_scanrast_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(_scanrast_multi_config)
  set(_consumer_build_type $<CONFIG>)
elseif(CMAKE_BUILD_TYPE)
  set(_consumer_build_type ${CMAKE_BUILD_TYPE})
else()
  set(_consumer_build_type Release)
endif()
string(REPLACE ";" "|" _consumer_prefix_path "${CMAKE_PREFIX_PATH}")

find_program(SCANRAST_GXX NAMES g++ DOC "g++ for the strict-warnings and C++17 consumer tests")
find_program(SCANRAST_CLANGXX NAMES clang++ DOC "clang++ for the strict-warnings and C++17 consumer tests")
set(_consumer_runs find_package add_subdirectory fetchcontent minimal)
set(_consumer_cxx17)
foreach(_compiler IN ITEMS GXX CLANGXX)
  if(SCANRAST_${_compiler})
    string(TOLOWER "${_compiler}" _name)
    string(REPLACE "clangxx" "clang" _name "${_name}")
    string(REPLACE "gxx" "gcc" _name "${_name}")
    list(APPEND _consumer_runs "strict_${_name}")
    set(_consumer_cxx_strict_${_name} "${SCANRAST_${_compiler}}")
    list(APPEND _consumer_cxx17 "${SCANRAST_${_compiler}}")
  else()
    message(STATUS "scanrast: no ${_compiler} program, its strict-warnings consumer test is not registered")
  endif()
endforeach()
if(_consumer_cxx17)
  list(APPEND _consumer_runs cxx17)
  list(JOIN _consumer_cxx17 "|" _consumer_cxx_cxx17)
endif()

foreach(run IN LISTS _consumer_runs)
  string(REGEX REPLACE "_(gcc|clang)$" "" mode "${run}")
  set(cxx "${CMAKE_CXX_COMPILER}")
  if(DEFINED _consumer_cxx_${run})
    set(cxx "${_consumer_cxx_${run}}")
  endif()
  set(extra)
  if(run STREQUAL "find_package" AND SCANRAST_INSTALL)
    list(APPEND extra "-DINSTALL_FROM=${CMAKE_BINARY_DIR}")
    if(TARGET scanrast_tool)
      list(APPEND extra -DEXPECT_TOOL=ON)
    endif()
  endif()
  add_test(NAME consumer_${run}
    COMMAND "${CMAKE_COMMAND}"
      "-DMODE=${mode}"
      "-DSCANRAST_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer/${run}"
      "-DCXX_COMPILER=${cxx}"
      "-DGENERATOR=${CMAKE_GENERATOR}"
      "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
      "-DBUILD_TYPE=${_consumer_build_type}"
      "-DPREFIX_PATH=${_consumer_prefix_path}"
      "-DGLM_DIR=${glm_DIR}"
      ${extra}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake")
  set_tests_properties(consumer_${run} PROPERTIES LABELS "consumer")
endforeach()
