# Uses an installed scanrast through find_package.
cmake_minimum_required(VERSION 3.20)
project(scanrast_consumer_find_package LANGUAGES CXX)

find_package(scanrast 0.1 REQUIRED)

if(TARGET scanrast_warnings OR TARGET scanrast::scanrast_warnings)
  message(FATAL_ERROR "the scanrast package must not export its warning flags")
endif()
message(STATUS "found scanrast ${scanrast_VERSION} in ${scanrast_DIR}")
if(CONSUMER_EXPECT_NO_IO)
  # Without scanrast::io in the package, asking for the component must fail.
  find_package(scanrast QUIET COMPONENTS io)
  if(scanrast_FOUND)
    message(FATAL_ERROR "find_package(scanrast COMPONENTS io) succeeded without scanrast::io")
  endif()
endif()

include("${CMAKE_CURRENT_SOURCE_DIR}/../common/targets.cmake")
