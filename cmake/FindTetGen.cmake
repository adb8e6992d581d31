# FindTetGen: TetGen as a library (Debian: libtet1.6-dev), the imported target tetgen::tetgen.
# Used by the tree (offline_mesh) and installed beside qiwarpConfig.cmake, which recreates the
# target for consumers of qiwarp::meshfix_vol (TetGen ships no CMake package of its own).
#   TETGEN_LIBRARY, TETGEN_INCLUDE_DIR  cache variables (set them for a TetGen in its own prefix)
find_library(TETGEN_LIBRARY tet)
find_path(TETGEN_INCLUDE_DIR tetgen.h)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(TetGen REQUIRED_VARS TETGEN_LIBRARY TETGEN_INCLUDE_DIR)
if(TetGen_FOUND AND NOT TARGET tetgen::tetgen)
  add_library(tetgen::tetgen UNKNOWN IMPORTED)
  set_target_properties(tetgen::tetgen PROPERTIES
    IMPORTED_LOCATION ${TETGEN_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${TETGEN_INCLUDE_DIR}
    INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)  # tetgen.h declares the library API only with it
endif()
