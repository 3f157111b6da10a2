# Fuzz targets (tests/fuzz/fuzz_NAME.cpp, each a LLVMFuzzerTestOneInput) and
# their seed corpora (tests/fuzz/corpus/NAME/).
#
#   SCANRAST_BUILD_TESTS (any compiler): replay_NAME runs the target on every
#     file of its seed corpus; ctest test fuzz_corpus_NAME (label "unit").
#   SCANRAST_BUILD_FUZZERS (clang only): fuzz_NAME, built with libFuzzer,
#     AddressSanitizer and UndefinedBehaviorSanitizer; ctest test fuzz_NAME
#     (label "fuzz") fuzzes it for SCANRAST_FUZZ_SECONDS, starting from the
#     seed corpus with the random seed SCANRAST_FUZZ_SEED (fixed, so that a
#     failing run can be repeated exactly; 0: a new seed each run), keeping
#     what it finds in the build directory
#     (fuzz/corpus/NAME) and writing a crashing input to fuzz/artifacts/.
#     By hand: build/DIR/fuzz/fuzz_NAME build/DIR/fuzz/corpus/NAME tests/fuzz/corpus/NAME

set(SCANRAST_FUZZ_TARGETS raw_pipeline nice_fan clipper mesh differential)
# fuzz_model (the model loader, scanrast::io) where the loader is built.
if(TARGET scanrast::model_libraries)
  list(APPEND SCANRAST_FUZZ_TARGETS model)
endif()
# Inputs up to 1024 bytes, but GLB files (a JSON chunk and a binary one) are rarely that small.
set(_fuzz_max_len_model 4096)
set(SCANRAST_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz_NAME ctest test fuzzes")
set(SCANRAST_FUZZ_SEED 1 CACHE STRING "libFuzzer's -seed for the fuzz_NAME ctest tests (0: random)")

set(_fuzz_build_fuzzers OFF)
if(SCANRAST_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_fuzz_build_fuzzers ON)
  else()
    message(WARNING "scanrast: SCANRAST_BUILD_FUZZERS needs clang (libFuzzer); the fuzzers are not built")
  endif()
endif()

set(_fuzz_sanitizers
  -fsanitize=fuzzer,address,undefined,float-cast-overflow,signed-integer-overflow
  -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

foreach(name IN LISTS SCANRAST_FUZZ_TARGETS)
  if(name STREQUAL "model")
    set(_fuzz_library_${name} scanrast::io)
  else()
    set(_fuzz_library_${name} scanrast::scanrast)
  endif()
  if(NOT DEFINED _fuzz_max_len_${name})
    set(_fuzz_max_len_${name} 1024)
  endif()
  set(seeds "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  if(SCANRAST_BUILD_TESTS)
    add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(replay_${name} PRIVATE ${_fuzz_library_${name}} scanrast_warnings)
    target_include_directories(replay_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")  # programs/
    set_target_properties(replay_${name} PROPERTIES SCANRAST_SCALAR_PASS ON)  # replayed at every width
    add_test(NAME fuzz_corpus_${name} COMMAND replay_${name} "${seeds}")
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS "unit")
  endif()
  if(_fuzz_build_fuzzers)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${_fuzz_library_${name}} scanrast_warnings)
    target_include_directories(fuzz_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_options(fuzz_${name} PRIVATE ${_fuzz_sanitizers})
    set_target_properties(fuzz_${name} PROPERTIES SCANRAST_INLINE_FAST_PATH ON)  # instrumented for coverage too
    target_link_options(fuzz_${name} PRIVATE ${_fuzz_sanitizers})
    set(found "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
    set(artifacts "${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}")
    file(MAKE_DIRECTORY "${found}" "${artifacts}")
    add_test(NAME fuzz_${name}
      COMMAND fuzz_${name} -max_total_time=${SCANRAST_FUZZ_SECONDS} -seed=${SCANRAST_FUZZ_SEED} -max_len=${_fuzz_max_len_${name}} -print_final_stats=1
              -artifact_prefix=${artifacts}/ "${found}" "${seeds}")
    set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz"
      TIMEOUT 600
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1")
  endif()
endforeach()
