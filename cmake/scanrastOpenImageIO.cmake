# scanrast_find_openimageio(): looks for OpenImageIO quietly and, when it is
# found, defines the imported target scanrast::OpenImageIO (its headers and
# libraries), which scanrast::io links. Nothing is defined when it is not
# found. Used by scanrast's own CMakeLists.txt and, installed next to it, by
# scanrastConfig.cmake, so that consumers get the same lookup.
#
# Tried in order:
#  1. a target OpenImageIO::OpenImageIO the project already has;
#  2. pkg-config's OpenImageIO, which Debian 12's libopenimageio-dev alone
#     provides;
#  3. find_package(OpenImageIO CONFIG). Debian 12's package configuration
#     fails unless the unrelated openimageio-tools is installed (it checks
#     for the command-line tools), hence pkg-config first. It also lists
#     /usr/include/opencv4 among its targets' include directories when
#     OpenCV's headers are not installed, and CMake refuses to generate with
#     a non-existent include directory: missing directories are dropped.
# CMAKE_DISABLE_FIND_PACKAGE_OpenImageIO turns off 2 and 3.
function(scanrast_find_openimageio)
  if(TARGET scanrast::OpenImageIO)
    return()
  endif()

  set(found "")
  if(TARGET OpenImageIO::OpenImageIO)
    set(found OpenImageIO::OpenImageIO)
  elseif(NOT CMAKE_DISABLE_FIND_PACKAGE_OpenImageIO)
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(scanrast_pc_OpenImageIO QUIET IMPORTED_TARGET OpenImageIO)
      if(TARGET PkgConfig::scanrast_pc_OpenImageIO)
        set(found PkgConfig::scanrast_pc_OpenImageIO)
      endif()
    endif()
    if(NOT found)
      find_package(OpenImageIO CONFIG QUIET)
      if(TARGET OpenImageIO::OpenImageIO)
        set(found OpenImageIO::OpenImageIO)
        foreach(target IN ITEMS OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
          if(NOT TARGET ${target})
            continue()
          endif()
          foreach(prop IN ITEMS INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
            get_target_property(dirs ${target} ${prop})
            if(dirs)
              set(kept)
              foreach(dir IN LISTS dirs)
                if(dir MATCHES "\\$<" OR EXISTS "${dir}")
                  list(APPEND kept "${dir}")
                endif()
              endforeach()
              set_target_properties(${target} PROPERTIES ${prop} "${kept}")
            endif()
          endforeach()
        endforeach()
      endif()
    endif()
  endif()

  if(found)
    add_library(scanrast::OpenImageIO INTERFACE IMPORTED)
    set_target_properties(scanrast::OpenImageIO PROPERTIES INTERFACE_LINK_LIBRARIES ${found})
  endif()
endfunction()
