# Header-only parts of host (multiarch) packages for a cross build.
#
# Debian's arch-independent headers live in /usr/include, and the packages' CMake configs export
# that folder as an include directory. Passing -isystem /usr/include to a cross compiler breaks
# libstdc++'s #include_next <stdlib.h> and mixes in host C headers, so a cross build sees only the
# one subfolder it needs, through a link in the build tree.
function(qiwarp_cross_header_dir out_var subdir)
  set(root ${PROJECT_BINARY_DIR}/cross-headers/${subdir})
  if(NOT EXISTS ${root}/${subdir})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK /usr/include/${subdir} ${root}/${subdir} SYMBOLIC)
  endif()
  set(${out_var} ${root} PARENT_SCOPE)
endfunction()

# hwy::hwy for the cross build: the arm64 library with only /usr/include/hwy visible.
if(NOT TARGET hwy::hwy)
  find_library(QIWARP_HWY_LIB hwy PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH REQUIRED)
  qiwarp_cross_header_dir(hwy_inc hwy)
  add_library(hwy::hwy UNKNOWN IMPORTED)
  set_target_properties(hwy::hwy PROPERTIES IMPORTED_LOCATION ${QIWARP_HWY_LIB}
                                            INTERFACE_INCLUDE_DIRECTORIES ${hwy_inc})
endif()
if(QIWARP_BUILD_TESTS AND NOT TARGET doctest::doctest)
  qiwarp_cross_header_dir(doctest_inc doctest)
  add_library(doctest::doctest INTERFACE IMPORTED)
  set_target_properties(doctest::doctest PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${doctest_inc})
endif()
