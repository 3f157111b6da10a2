# Uses scanrast through FetchContent, from a local source tree (no download).
cmake_minimum_required(VERSION 3.20)
project(scanrast_consumer_fetchcontent LANGUAGES CXX)

set(SCANRAST_SOURCE_DIR "" CACHE PATH "scanrast source tree")
if(NOT EXISTS "${SCANRAST_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "SCANRAST_SOURCE_DIR='${SCANRAST_SOURCE_DIR}' is not a scanrast source tree")
endif()

include(FetchContent)
FetchContent_Declare(scanrast SOURCE_DIR "${SCANRAST_SOURCE_DIR}")
FetchContent_MakeAvailable(scanrast)

if(NOT TARGET scanrast::scanrast)
  message(FATAL_ERROR "FetchContent_MakeAvailable(scanrast) did not define scanrast::scanrast")
endif()
foreach(target IN ITEMS scanrast_doctest_main scanrast_header_check scanrast_tool scanrast_warnings)
  if(TARGET ${target})
    message(FATAL_ERROR "scanrast's developer target ${target} was added to a consumer build")
  endif()
endforeach()

include("${CMAKE_CURRENT_SOURCE_DIR}/../common/targets.cmake")
