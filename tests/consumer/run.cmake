# Builds and runs one of the consumer projects next to this script, to check
# that scanrast can be used from another CMake project.
#
#   cmake -DMODE=<find_package|add_subdirectory|fetchcontent|minimal|strict|cxx17>
#         -DSCANRAST_SOURCE_DIR=<scanrast source tree>
#         -DWORK_DIR=<scratch directory, wiped first>
#         -DCXX_COMPILER=<C++ compiler; cxx17: compilers, separated by |>
#         [-DGENERATOR=<CMake generator>] [-DMAKE_PROGRAM=<build tool>]
#         [-DBUILD_TYPE=<configuration, default Release>]
#         [-DPREFIX_PATH=<dir|dir|...>] [-DGLM_DIR=<glm package dir>]
#         [-DINSTALL_FROM=<scanrast build tree>] [-DEXPECT_TOOL=ON]
#         -P run.cmake
#
# find_package:     installs scanrast into WORK_DIR/prefix (INSTALL_FROM, the
#                   build tree running the tests, if given: then with
#                   scanrast::io and, with EXPECT_TOOL, the scanrast command,
#                   which is run; else a fresh configure of scanrast alone),
#                   then builds find_package/ against that prefix.
# add_subdirectory: builds add_subdirectory/, which adds the scanrast tree.
# fetchcontent:     builds fetchcontent/, which gets the tree via FetchContent.
#   find_package and add_subdirectory build and run scanrast_consumer_io
#   (scanrast::io: writes a PNG and reads it back), fetchcontent
#   scanrast_consumer (scanrast::scanrast); each must exit with status 0.
# minimal:          configures scanrast with doctest, CLI11, Google Benchmark
#                   and OpenImageIO hidden: no CMake warning, installs headers
#                   and package files but no scanrast::io, and an explicit
#                   -DSCANRAST_BUILD_TESTS=ON fails clearly; then find_package/
#                   builds against it, with scanrast::io absent.
# strict:           builds strict/: every public header on its own and the
#                   README's example, with -Wall ... -Werror, scanrast's
#                   include directory a plain -I; runs the example.
# cxx17:            compiles each public header with -std=c++17 with each
#                   compiler: exactly one error, naming C++20.
cmake_minimum_required(VERSION 3.20)

foreach(var IN ITEMS MODE SCANRAST_SOURCE_DIR WORK_DIR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT MODE MATCHES "^(find_package|add_subdirectory|fetchcontent|minimal|strict|cxx17)$")
  message(FATAL_ERROR "run.cmake: unknown MODE '${MODE}'")
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
string(REPLACE "|" ";" PREFIX_PATH "${PREFIX_PATH}")

set(prefix "${WORK_DIR}/prefix")

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(fail message)
  message(FATAL_ERROR "[consumer_${MODE}] ${message}")
endfunction()

function(run_step description)
  message(STATUS "[consumer_${MODE}] ${description}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    fail("${description}: failed (${rc})")
  endif()
endfunction()

function(check_exists path)
  if(NOT EXISTS "${path}")
    fail("${path} does not exist")
  endif()
endfunction()

if(MODE STREQUAL "cxx17")
  string(REPLACE "|" ";" compilers "${CXX_COMPILER}")
  file(GLOB_RECURSE headers RELATIVE "${SCANRAST_SOURCE_DIR}/include"
    "${SCANRAST_SOURCE_DIR}/include/scanrast/*.hpp")
  # Not headers to include alone: the fast path's per-pass bodies and the pass loop that compiles them.
  list(FILTER headers EXCLUDE REGEX "scanrast/fast/pass/|scanrast/programs/|(foreach_pass|program_passes)\\.hpp$")
  list(SORT headers)
  foreach(cxx IN LISTS compilers)
    foreach(header IN LISTS headers)
      string(MAKE_C_IDENTIFIER "${header}" name)
      set(source "${WORK_DIR}/${name}.cpp")
      file(WRITE "${source}" "#include <${header}>\n")
      execute_process(
        COMMAND "${cxx}" -std=c++17 -fsyntax-only "-I${SCANRAST_SOURCE_DIR}/include" "${source}"
        RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
      # Error diagnostics ("file:line:col: error: ..."; the quoted source line
      # and clang's "1 error generated." are not counted).
      string(REGEX MATCHALL "[^\n]*: (fatal )?error:[^\n]*" errors "${out}")
      list(LENGTH errors count)
      if(rc EQUAL 0 OR NOT out MATCHES "scanrast needs C\\+\\+20" OR NOT count EQUAL 1)
        fail("${cxx} -std=c++17 with <${header}>: expected one error naming C++20 (exit ${rc}, "
             "${count} error lines):\n${out}")
      endif()
    endforeach()
    list(LENGTH headers n)
    message(STATUS "[consumer_${MODE}] ${cxx}: ${n} headers, one error naming C++20 each")
  endforeach()
  message(STATUS "[consumer_${MODE}] passed")
  return()
endif()

# Settings shared by every configure step, passed as an initial cache file so
# that list values survive intact.
set(prefix_path ${PREFIX_PATH})
if(MODE MATCHES "^(find_package|minimal)$")
  list(PREPEND prefix_path "${prefix}")
endif()
set(init_cache "${WORK_DIR}/init-cache.cmake")
file(WRITE "${init_cache}"
  "set(CMAKE_CXX_COMPILER [==[${CXX_COMPILER}]==] CACHE FILEPATH \"\")\n"
  "set(CMAKE_BUILD_TYPE [==[${BUILD_TYPE}]==] CACHE STRING \"\")\n"
  "set(CMAKE_PREFIX_PATH [==[${prefix_path}]==] CACHE STRING \"\")\n")
if(MAKE_PROGRAM)
  file(APPEND "${init_cache}" "set(CMAKE_MAKE_PROGRAM [==[${MAKE_PROGRAM}]==] CACHE FILEPATH \"\")\n")
endif()
if(GLM_DIR)
  file(APPEND "${init_cache}" "set(glm_DIR [==[${GLM_DIR}]==] CACHE PATH \"\")\n")
endif()

set(generator_args)
if(GENERATOR)
  set(generator_args -G "${GENERATOR}")
endif()
set(build_args --config "${BUILD_TYPE}" --parallel 2)
set(consumer_args)

if(MODE STREQUAL "find_package" AND INSTALL_FROM)
  run_step("install ${INSTALL_FROM} into ${prefix}"
    "${CMAKE_COMMAND}" --install "${INSTALL_FROM}" --config "${BUILD_TYPE}" --prefix "${prefix}")
  check_exists("${prefix}/include/scanrast/scanrast.hpp")
  check_exists("${prefix}/lib/cmake/scanrast/scanrastIOTargets.cmake")
  if(EXPECT_TOOL)
    set(tool "${prefix}/bin/scanrast")
    if(EXISTS "${tool}.exe")
      set(tool "${tool}.exe")
    endif()
    check_exists("${tool}")
    run_step("run the installed command"
      "${tool}" scene sphere --size 32x24 --out "${WORK_DIR}/tool.png")
    check_exists("${WORK_DIR}/tool.png")
  endif()
elseif(MODE STREQUAL "find_package")
  set(scanrast_build "${WORK_DIR}/scanrast-build")
  run_step("configure scanrast for installation"
    "${CMAKE_COMMAND}" ${generator_args} -C "${init_cache}"
      -S "${SCANRAST_SOURCE_DIR}" -B "${scanrast_build}"
      -DSCANRAST_BUILD_TESTS=OFF
      -DSCANRAST_BUILD_EXAMPLES=OFF
      -DSCANRAST_BUILD_TOOLS=OFF
      -DSCANRAST_BUILD_BENCH=OFF
      -DSCANRAST_INSTALL=ON
      "-DCMAKE_INSTALL_PREFIX=${prefix}")
  run_step("build scanrast" "${CMAKE_COMMAND}" --build "${scanrast_build}" ${build_args})
  run_step("install scanrast into ${prefix}"
    "${CMAKE_COMMAND}" --install "${scanrast_build}" --config "${BUILD_TYPE}")
  check_exists("${prefix}/include/scanrast/scanrast.hpp")
elseif(MODE STREQUAL "minimal")
  # Hidden: the packages' CMake files, and pkg-config's search path (an empty
  # directory), through which OpenImageIO is found otherwise.
  set(no_pkgconfig "${WORK_DIR}/no-pkgconfig")
  file(MAKE_DIRECTORY "${no_pkgconfig}")
  set(hide
    "${CMAKE_COMMAND}" -E env "PKG_CONFIG_LIBDIR=${no_pkgconfig}" "PKG_CONFIG_PATH=${no_pkgconfig}"
    "${CMAKE_COMMAND}" ${generator_args} -C "${init_cache}" -S "${SCANRAST_SOURCE_DIR}"
      -DCMAKE_DISABLE_FIND_PACKAGE_doctest=ON
      -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON
      -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
      -DCMAKE_DISABLE_FIND_PACKAGE_OpenImageIO=ON
      "-DCMAKE_INSTALL_PREFIX=${prefix}")
  set(scanrast_build "${WORK_DIR}/scanrast-build")
  message(STATUS "[consumer_${MODE}] configure scanrast with only GLM")
  execute_process(COMMAND ${hide} -B "${scanrast_build}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    fail("configuring with only GLM failed (${rc})")
  endif()
  if(out MATCHES "CMake [A-Za-z ]*Warning")
    fail("configuring with only GLM printed a CMake warning")
  endif()
  if(NOT out MATCHES "scanrast: not building tests")
    fail("configuring with only GLM did not say that the tests are skipped")
  endif()
  run_step("build scanrast" "${CMAKE_COMMAND}" --build "${scanrast_build}" ${build_args})
  run_step("install scanrast into ${prefix}"
    "${CMAKE_COMMAND}" --install "${scanrast_build}" --config "${BUILD_TYPE}")
  check_exists("${prefix}/include/scanrast/scanrast.hpp")
  check_exists("${prefix}/include/scanrast/io/image.hpp")
  check_exists("${prefix}/lib/cmake/scanrast/scanrastConfig.cmake")
  foreach(absent IN ITEMS lib/cmake/scanrast/scanrastIOTargets.cmake bin/scanrast)
    if(EXISTS "${prefix}/${absent}")
      fail("${absent} was installed although OpenImageIO and CLI11 were hidden")
    endif()
  endforeach()

  message(STATUS "[consumer_${MODE}] configure with -DSCANRAST_BUILD_TESTS=ON and doctest hidden")
  execute_process(COMMAND ${hide} -B "${WORK_DIR}/tests-on-build" -DSCANRAST_BUILD_TESTS=ON
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc EQUAL 0 OR NOT out MATCHES "SCANRAST_BUILD_TESTS is ON but not found: doctest")
    fail("an explicit SCANRAST_BUILD_TESTS=ON without doctest did not fail clearly (${rc}):\n${out}")
  endif()
  set(consumer_args -DCONSUMER_IO=OFF -DCONSUMER_EXPECT_NO_IO=ON)
elseif(MODE STREQUAL "fetchcontent")
  set(consumer_args -DCONSUMER_IO=OFF)
endif()

set(consumer_source_dir "${CMAKE_CURRENT_LIST_DIR}/${MODE}")
if(MODE STREQUAL "minimal")
  set(consumer_source_dir "${CMAKE_CURRENT_LIST_DIR}/find_package")
endif()
set(consumer_build "${WORK_DIR}/consumer-build")
if(NOT MODE MATCHES "^(find_package|minimal)$")
  list(APPEND consumer_args "-DSCANRAST_SOURCE_DIR=${SCANRAST_SOURCE_DIR}")
endif()
run_step("configure the ${MODE} consumer"
  "${CMAKE_COMMAND}" ${generator_args} -C "${init_cache}"
    -S "${consumer_source_dir}" -B "${consumer_build}" ${consumer_args})
run_step("build the ${MODE} consumer" "${CMAKE_COMMAND}" --build "${consumer_build}" ${build_args})

if(MODE STREQUAL "strict")
  # The flags must reach scanrast's headers: every command has them, and the
  # include directory is not a system one (warnings there would be hidden).
  set(include_dir "${SCANRAST_SOURCE_DIR}/include")
  file(READ "${consumer_build}/compile_commands.json" commands)
  string(JSON n LENGTH "${commands}")
  if(n EQUAL 0)
    fail("compile_commands.json lists no command")
  endif()
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON command GET "${commands}" ${i} command)
    string(FIND "${command}" "-I${include_dir} " plain)
    string(FIND "${command}" "-isystem ${include_dir} " system)
    if(plain LESS 0 OR NOT system LESS 0 OR NOT command MATCHES "-Wsign-conversion -Werror")
      fail("not compiled with strict warnings on scanrast's headers: ${command}")
    endif()
  endforeach()
  message(STATUS "[consumer_${MODE}] ${n} translation units with -I${include_dir} and -Werror")
  set(executables readme_example readme_program)
elseif(MODE MATCHES "^(minimal|fetchcontent)$")
  set(executables scanrast_consumer)
else()
  set(executables scanrast_consumer_io)
endif()

foreach(name IN LISTS executables)
  set(exe "${consumer_build}/bin/${name}")
  if(EXISTS "${exe}.exe")
    set(exe "${exe}.exe")
  endif()
  check_exists("${exe}")
  if(name STREQUAL "readme_example")
    execute_process(COMMAND "${exe}" WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      fail("${exe} failed (${rc})")
    endif()
    check_exists("${WORK_DIR}/sphere.png")
  elseif(name STREQUAL "scanrast_consumer_io")
    run_step("run ${exe}" "${exe}" "${WORK_DIR}/consumer.png")
    check_exists("${WORK_DIR}/consumer.png")
  else()
    run_step("run ${exe}" "${exe}")
  endif()
endforeach()
message(STATUS "[consumer_${MODE}] passed")
