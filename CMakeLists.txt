cmake_minimum_required(VERSION 3.20)

project(scanrast
  VERSION 0.1.0
  DESCRIPTION "Header-only C++20 software rasterizer for lit triangle meshes"
  LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Top-level detection: developer targets (tests, examples, tools, benchmarks)
# and installation default to ON only when scanrast is the project being built,
# and to OFF when it is consumed through add_subdirectory or FetchContent.
# ---------------------------------------------------------------------------
if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.21)
  set(SCANRAST_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
elseif(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SCANRAST_IS_TOP_LEVEL ON)
else()
  set(SCANRAST_IS_TOP_LEVEL OFF)
endif()

# The developer targets are ON, OFF or AUTO. AUTO, the default at top level, builds
# each when its dependencies are found (and says once which are skipped), so that
# configuring scanrast just to install it needs only GLM; ON requires them.
if(SCANRAST_IS_TOP_LEVEL)
  set(_scanrast_dev_default AUTO)
else()
  set(_scanrast_dev_default OFF)
endif()
set(_scanrast_doc_TESTS    "Build and register the scanrast tests (needs doctest, OpenImageIO; the model tests tinyobjloader, TinyGLTF)")
set(_scanrast_doc_EXAMPLES "Build the scanrast examples (needs OpenImageIO)")
set(_scanrast_doc_TOOLS    "Build the scanrast command-line tool (needs CLI11, OpenImageIO, tinyobjloader, TinyGLTF)")
set(_scanrast_doc_BENCH    "Build the scanrast benchmarks (needs Google Benchmark)")
foreach(_part IN ITEMS TESTS EXAMPLES TOOLS BENCH)
  # A value the parent project set as a normal variable stands, as with option().
  if(NOT DEFINED SCANRAST_BUILD_${_part})
    set(SCANRAST_BUILD_${_part} ${_scanrast_dev_default} CACHE STRING "${_scanrast_doc_${_part}}: ON, OFF or AUTO")
    set_property(CACHE SCANRAST_BUILD_${_part} PROPERTY STRINGS AUTO ON OFF)
  endif()
endforeach()
option(SCANRAST_INSTALL        "Generate the scanrast install rules"    ${SCANRAST_IS_TOP_LEVEL})
option(SCANRAST_BUILD_FUZZERS  "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(SCANRAST_CONSUMER_TESTS "With the tests: also the ones that build other projects using scanrast" ON)
option(SCANRAST_HEADER_CHECKS  "With the tests: compile every public header on its own" ON)
option(SCANRAST_WERROR         "Treat warnings as errors in scanrast's own targets" OFF)
# The fast path is compiled for every x86-64 SIMD width and picks one at run
# time (scanrast/fast/targets.hpp), so scanrast's own targets (tests, tools,
# examples, benchmarks) are built with default flags, as a consumer's would
# be, and with the scalar pass too (SCANRAST_DISPATCH_SCALAR), so that the
# tests can run every width (SCANRAST_SIMD_WIDTH=16, 8, 4 or 1 in the
# environment). SCANRAST_NATIVE adds -march=native; SCANRAST_SIMD_WIDTH
# compiles one width only (no run-time choice).
option(SCANRAST_NATIVE         "Build scanrast's own targets with -march=native" OFF)
set(SCANRAST_SIMD_WIDTH "" CACHE STRING "Compile only this SIMD width into scanrast's own targets (16, 8, 4, 1)")

# Language level for scanrast's own targets (directory scope: a parent project
# keeps its own settings; consumers get at least C++20 from the compile feature
# on the library target).
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 20)
endif()
if(NOT DEFINED CMAKE_CXX_STANDARD_REQUIRED)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
endif()
if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

if(SCANRAST_IS_TOP_LEVEL)
  get_property(_scanrast_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(NOT _scanrast_multi_config AND NOT CMAKE_BUILD_TYPE)
    message(STATUS "scanrast: no build type given, defaulting to Release")
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
  endif()
  if(NOT DEFINED CMAKE_EXPORT_COMPILE_COMMANDS)
    set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  endif()
endif()

include(GNUInstallDirs)
include("${PROJECT_SOURCE_DIR}/cmake/scanrastCpuFeatures.cmake")

# ---------------------------------------------------------------------------
# The library: header-only, depends on glm (and the platform thread library).
# ---------------------------------------------------------------------------
if(NOT TARGET glm::glm)
  find_package(glm CONFIG REQUIRED)
endif()
find_package(Threads REQUIRED)

add_library(scanrast INTERFACE)
add_library(scanrast::scanrast ALIAS scanrast)
target_include_directories(scanrast INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(scanrast INTERFACE cxx_std_20)
target_link_libraries(scanrast INTERFACE glm::glm Threads::Threads)

# scanrast::io, for the headers under include/scanrast/io/: scanrast and
# OpenImageIO. Only defined when OpenImageIO is found.
include("${PROJECT_SOURCE_DIR}/cmake/scanrastOpenImageIO.cmake")
scanrast_find_openimageio()
if(TARGET scanrast::OpenImageIO)
  add_library(scanrast_io INTERFACE)
  add_library(scanrast::io ALIAS scanrast_io)
  set_target_properties(scanrast_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(scanrast_io INTERFACE scanrast::scanrast scanrast::OpenImageIO)
  # <scanrast/io/model.hpp> needs tinyobjloader and TinyGLTF: Debian's
  # packages (and both projects' own installs) ship them compiled, so the
  # model loader links their libraries and scanrast stays header-only.
  include("${PROJECT_SOURCE_DIR}/cmake/scanrastModelLibraries.cmake")
  scanrast_find_model_libraries()
  if(TARGET scanrast::model_libraries)
    target_link_libraries(scanrast_io INTERFACE scanrast::model_libraries)
    set(SCANRAST_IO_MODELS ON)
  else()
    set(SCANRAST_IO_MODELS OFF)
    message(STATUS "scanrast: scanrast::io without <scanrast/io/model.hpp> (no tinyobjloader or TinyGLTF)")
  endif()
  # For projects that add scanrast as a subdirectory (the imported target above is not visible there).
  set_property(TARGET scanrast_io PROPERTY SCANRAST_MODELS ${SCANRAST_IO_MODELS})
endif()

# ---------------------------------------------------------------------------
# Which developer targets to build: AUTO becomes ON when the dependencies are
# found, and an explicit ON with a dependency missing is an error.
# ---------------------------------------------------------------------------
set(_scanrast_needs_TESTS doctest OpenImageIO)
set(_scanrast_needs_EXAMPLES OpenImageIO)
set(_scanrast_needs_TOOLS CLI11 OpenImageIO tinyobjloader TinyGLTF)
set(_scanrast_needs_BENCH benchmark)
set(_scanrast_skipped)
foreach(_part IN ITEMS TESTS EXAMPLES TOOLS BENCH)
  string(TOUPPER "${SCANRAST_BUILD_${_part}}" _value)
  if(NOT _value STREQUAL "AUTO" AND NOT SCANRAST_BUILD_${_part})
    continue()
  endif()
  set(_missing)
  foreach(_dep IN LISTS _scanrast_needs_${_part})
    if(_dep STREQUAL "OpenImageIO")
      set(_found OFF)
      if(TARGET scanrast::OpenImageIO)
        set(_found ON)
      endif()
    else()
      find_package(${_dep} CONFIG QUIET)
      set(_found ${${_dep}_FOUND})
    endif()
    if(NOT _found)
      list(APPEND _missing ${_dep})
    endif()
  endforeach()
  string(TOLOWER "${_part}" _name)
  if(NOT _missing)
    set(SCANRAST_BUILD_${_part} ON)
  elseif(_value STREQUAL "AUTO")
    set(SCANRAST_BUILD_${_part} OFF)
    list(JOIN _missing ", " _missing)
    list(APPEND _scanrast_skipped "${_name} (no ${_missing})")
  else()
    list(JOIN _missing ", " _missing)
    message(FATAL_ERROR "scanrast: SCANRAST_BUILD_${_part} is ON but not found: ${_missing}. Install it "
      "(scripts/lib.sh lists Debian's packages) or configure with -DSCANRAST_BUILD_${_part}=OFF (or AUTO).")
  endif()
endforeach()
if(_scanrast_skipped)
  list(JOIN _scanrast_skipped "; " _scanrast_skipped)
  message(STATUS "scanrast: not building ${_scanrast_skipped}")
endif()

# ---------------------------------------------------------------------------
# Warning flags for scanrast's own executables (never installed or exported).
# ---------------------------------------------------------------------------
if(SCANRAST_BUILD_TESTS OR SCANRAST_BUILD_EXAMPLES OR SCANRAST_BUILD_TOOLS OR SCANRAST_BUILD_BENCH OR
   SCANRAST_BUILD_FUZZERS)
  add_library(scanrast_warnings INTERFACE)
  if(MSVC)
    target_compile_options(scanrast_warnings INTERFACE /W4)
    if(SCANRAST_WERROR)
      target_compile_options(scanrast_warnings INTERFACE /WX)
    endif()
  else()
    target_compile_options(scanrast_warnings INTERFACE -Wall -Wextra -Wpedantic)
    # GCC 12 at -O3 reports std::string's own memcpy as overlapping (bug 105329).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(scanrast_warnings INTERFACE -Wno-restrict)
    endif()
    if(SCANRAST_WERROR)
      target_compile_options(scanrast_warnings INTERFACE -Werror)
    endif()
    if(SCANRAST_NATIVE)
      target_compile_options(scanrast_warnings INTERFACE -march=native)
    endif()
  endif()
  if(NOT SCANRAST_SIMD_WIDTH STREQUAL "")
    target_compile_definitions(scanrast_warnings INTERFACE SCANRAST_SIMD_WIDTH=${SCANRAST_SIMD_WIDTH})
  else()
    # Which passes each of scanrast's own targets compiles: the tests, the
    # fuzz replays and the command (target property SCANRAST_SCALAR_PASS) also
    # the scalar one, to run the suite at every width; the AVX-512 pass only
    # where this machine runs it, or in a
    # target with SCANRAST_EVERY_PASS (tests/fast/dispatch_test, so that it
    # always compiles): the others would only take build time.
    scanrast_cpu_has_avx512(_scanrast_build_machine_avx512)
    target_compile_definitions(scanrast_warnings INTERFACE
      $<$<BOOL:$<TARGET_PROPERTY:SCANRAST_SCALAR_PASS>>:SCANRAST_DISPATCH_SCALAR=1>)
    if(NOT _scanrast_build_machine_avx512)
      target_compile_definitions(scanrast_warnings INTERFACE
        $<$<NOT:$<BOOL:$<TARGET_PROPERTY:SCANRAST_EVERY_PASS>>>:SCANRAST_DISPATCH_SKIP_16>)
    endif()
  endif()

  # The fast path's own code (every pass of its rasterizers and built-in
  # programs) compiled once, in scanrast_fast_path, for all of scanrast's
  # own targets, which are built with SCANRAST_EXTERN_FAST_PATH (see
  # include/scanrast/fast/targets.hpp): a test that draws compiles in a third
  # of the time. A target with SCANRAST_INLINE_FAST_PATH compiles it itself,
  # as a consumer does by default: the libFuzzer targets (their coverage
  # instrumentation must reach it), the header checks, and the tests that
  # call one pass's lane functions or compile every pass.
  add_library(scanrast_fast_path STATIC EXCLUDE_FROM_ALL "${PROJECT_SOURCE_DIR}/cmake/fast_path_instance.cpp")
  target_link_libraries(scanrast_fast_path PUBLIC scanrast::scanrast PRIVATE scanrast_warnings)
  set_target_properties(scanrast_fast_path PROPERTIES SCANRAST_INLINE_FAST_PATH ON SCANRAST_SCALAR_PASS ON)
  set(_scanrast_shared_fast_path $<NOT:$<BOOL:$<TARGET_PROPERTY:SCANRAST_INLINE_FAST_PATH>>>)
  target_compile_definitions(scanrast_warnings INTERFACE $<${_scanrast_shared_fast_path}:SCANRAST_EXTERN_FAST_PATH=1>)
  target_link_libraries(scanrast_warnings INTERFACE $<${_scanrast_shared_fast_path}:scanrast_fast_path>)
endif()

# ---------------------------------------------------------------------------
# Installation and package configuration.
# ---------------------------------------------------------------------------
if(SCANRAST_INSTALL)
  include(CMakePackageConfigHelpers)

  set(SCANRAST_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/scanrast")

  install(TARGETS scanrast EXPORT scanrastTargets)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/scanrast"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT scanrastTargets
    NAMESPACE scanrast::
    DESTINATION "${SCANRAST_CMAKE_INSTALL_DIR}")
  # scanrast::io in an export set of its own, which scanrastConfig.cmake loads
  # only when it finds OpenImageIO (with the helper installed next to it).
  if(TARGET scanrast_io)
    install(TARGETS scanrast_io EXPORT scanrastIOTargets)
    install(EXPORT scanrastIOTargets
      NAMESPACE scanrast::
      DESTINATION "${SCANRAST_CMAKE_INSTALL_DIR}")
  endif()
  install(FILES "${PROJECT_SOURCE_DIR}/cmake/scanrastOpenImageIO.cmake"
    "${PROJECT_SOURCE_DIR}/cmake/scanrastModelLibraries.cmake"
    DESTINATION "${SCANRAST_CMAKE_INSTALL_DIR}")

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/scanrastConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/scanrastConfig.cmake"
    INSTALL_DESTINATION "${SCANRAST_CMAKE_INSTALL_DIR}")
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/scanrastConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
  install(FILES
    "${PROJECT_BINARY_DIR}/scanrastConfig.cmake"
    "${PROJECT_BINARY_DIR}/scanrastConfigVersion.cmake"
    DESTINATION "${SCANRAST_CMAKE_INSTALL_DIR}")
  install(FILES "${PROJECT_SOURCE_DIR}/LICENSE"
    DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/scanrast")
endif()

# ---------------------------------------------------------------------------
# Developer targets. Each directory is added only when its option is on and it
# has a CMakeLists.txt. tools/ comes before tests/ so that tests can depend on
# the command-line tool.
# ---------------------------------------------------------------------------
if(SCANRAST_BUILD_TESTS OR SCANRAST_BUILD_FUZZERS)
  enable_testing()
endif()

if(SCANRAST_BUILD_TOOLS AND EXISTS "${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt")
  add_subdirectory(tools)
endif()
if(SCANRAST_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()
if(SCANRAST_BUILD_TESTS AND EXISTS "${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt")
  add_subdirectory(tests)
endif()
# The fuzz targets: their corpus replay with the tests, libFuzzer builds on request.
if((SCANRAST_BUILD_TESTS OR SCANRAST_BUILD_FUZZERS) AND EXISTS "${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt")
  add_subdirectory(tests/fuzz "${PROJECT_BINARY_DIR}/fuzz")
endif()
if(SCANRAST_BUILD_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
