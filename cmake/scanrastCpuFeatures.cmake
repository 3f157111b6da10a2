# What the machine that configures the build runs, from /proc/cpuinfo (Linux,
# x86-64): scanrast's own targets leave out the SIMD passes it cannot run,
# and build the lane tests for those it can. Elsewhere: none.
# Each width's features are also in include/scanrast/fast/targets.hpp
# (cpu_runs, pass_requirement), for run time: keep the two in step.
function(_scanrast_cpu_has out_var)
  set(result FALSE)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EXISTS /proc/cpuinfo)
    file(READ /proc/cpuinfo cpuinfo)
    string(REGEX MATCH "flags[^\n]*" flags "${cpuinfo}")
    set(flags " ${flags} ")
    set(result TRUE)
    foreach(feature IN LISTS ARGN)
      if(NOT flags MATCHES " ${feature} ")
        set(result FALSE)
      endif()
    endforeach()
  endif()
  set(${out_var} ${result} PARENT_SCOPE)
endfunction()

function(scanrast_cpu_has_avx2 out_var)
  _scanrast_cpu_has(result avx2 fma bmi1 bmi2 popcnt)
  set(${out_var} ${result} PARENT_SCOPE)
endfunction()

function(scanrast_cpu_has_avx512 out_var)
  _scanrast_cpu_has(result avx2 fma bmi1 bmi2 popcnt avx512f avx512bw avx512dq avx512vl avx512cd)
  set(${out_var} ${result} PARENT_SCOPE)
endfunction()
