# Uses scanrast as a subdirectory of another project.
cmake_minimum_required(VERSION 3.20)
project(scanrast_consumer_add_subdirectory LANGUAGES CXX)

set(SCANRAST_SOURCE_DIR "" CACHE PATH "scanrast source tree")
if(NOT EXISTS "${SCANRAST_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "SCANRAST_SOURCE_DIR='${SCANRAST_SOURCE_DIR}' is not a scanrast source tree")
endif()

add_subdirectory("${SCANRAST_SOURCE_DIR}" scanrast)

if(NOT TARGET scanrast::scanrast)
  message(FATAL_ERROR "add_subdirectory(scanrast) did not define scanrast::scanrast")
endif()
foreach(option IN ITEMS SCANRAST_BUILD_TESTS SCANRAST_BUILD_EXAMPLES
                        SCANRAST_BUILD_TOOLS SCANRAST_BUILD_BENCH SCANRAST_INSTALL)
  if(${option})
    message(FATAL_ERROR "${option} must default to OFF in a subproject")
  endif()
endforeach()
foreach(target IN ITEMS scanrast_doctest_main scanrast_header_check scanrast_tool scanrast_warnings)
  if(TARGET ${target})
    message(FATAL_ERROR "scanrast's developer target ${target} was added to a consumer build")
  endif()
endforeach()

include("${CMAKE_CURRENT_SOURCE_DIR}/../common/targets.cmake")
