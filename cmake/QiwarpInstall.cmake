# Libraries and installation (GNUInstallDirs layout), shared by every folder that builds a library
# or installs something. See docs/install.md for the layout and the reasons behind it.
#
# qiwarp_add_library(NAME [SOURCES...]): a qiwarp library, SHARED or STATIC by QIWARP_BUILD_SHARED,
#   named libqiwarp_NAME (so it cannot collide with another package's generic name in /usr/lib),
#   with an SONAME (VERSION / SOVERSION), an ALIAS qiwarp::NAME (what find_package() users write,
#   so add_subdirectory() users write the same), and, when QIWARP_INSTALL is on, installed into
#   the export set qiwarpTargets with an $ORIGIN-relative RPATH.
# qiwarp_install_headers(DIR): installs DIR's contents into ${CMAKE_INSTALL_INCLUDEDIR}, so that
#   #include <rt_resample/...> works with -I<prefix>/include exactly as with -I<DIR> in the tree.
# qiwarp_install_programs(TARGET...): installs tools into ${CMAKE_INSTALL_BINDIR}.
# qiwarp_install_rpath(TARGET DESTINATION): the target, installed into DESTINATION (relative to the
#   prefix, e.g. ${CMAKE_INSTALL_BINDIR} or ${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0), finds qiwarp's
#   shared libraries in ${CMAKE_INSTALL_LIBDIR} through an $ORIGIN-relative RPATH, so an installed
#   tree works from any prefix without LD_LIBRARY_PATH.
# qiwarp_install_package(): (top level, last) the CMake package and qiwarp.pc.
include_guard(GLOBAL)
include(GNUInstallDirs)

# Where the installed generated kernel header lives: include/qiwarp/generated/qi_kernels.h, so that
# "generated/qi_kernels.h" resolves with -I<prefix>/include/qiwarp as it does with -Irt_resample in
# the tree, without a generic include/generated/ folder in a shared /usr/include.
set(QIWARP_INSTALL_GENERATED_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/qiwarp)
# Data (calibrations, the kernels' JSON twin).
set(QIWARP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/qiwarp)
set(QIWARP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/qiwarp)

function(qiwarp_install_rpath target destination)
  if(IS_ABSOLUTE "${destination}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    # An absolute destination is not relocatable anyway: point at the absolute libdir.
    set(rpath "${CMAKE_INSTALL_FULL_LIBDIR}")
  else()
    file(RELATIVE_PATH rel "/${destination}" "/${CMAKE_INSTALL_LIBDIR}")
    if(rel STREQUAL "")
      set(rpath "$ORIGIN")
    else()
      set(rpath "$ORIGIN/${rel}")
    endif()
  endif()
  # INSTALL_RPATH_USE_LINK_PATH: dependencies found outside the system directories (e.g. Highway in
  # its own prefix) stay found after installation too.
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "${rpath}" INSTALL_RPATH_USE_LINK_PATH TRUE)
endfunction()

if(QIWARP_BUILD_SHARED)
  set(QIWARP_LIBRARY_TYPE SHARED)
else()
  set(QIWARP_LIBRARY_TYPE STATIC)
endif()

function(qiwarp_add_library name)
  add_library(${name} ${QIWARP_LIBRARY_TYPE} ${ARGN})
  add_library(qiwarp::${name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES
    OUTPUT_NAME qiwarp_${name}
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
  # GCC treats exported functions of a -fPIC shared object as interposable: no inlining or local
  # binding of calls between them. The engine's speed was tuned as a static build (bench/README.md);
  # this flag keeps the same code generation in the shared library. Nobody interposes qiwarp's symbols.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
  if(QIWARP_INSTALL)
    install(TARGETS ${name} EXPORT qiwarpTargets
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
      INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    qiwarp_install_rpath(${name} ${CMAKE_INSTALL_LIBDIR})
    set_property(GLOBAL APPEND PROPERTY QIWARP_EXPORTED_LIBRARIES ${name})
  endif()
endfunction()

function(qiwarp_install_headers dir)
  if(QIWARP_INSTALL)
    install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  endif()
endfunction()

function(qiwarp_install_programs)
  if(QIWARP_INSTALL)
    foreach(t IN LISTS ARGN)
      install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
      qiwarp_install_rpath(${t} ${CMAKE_INSTALL_BINDIR})
      set_property(GLOBAL APPEND PROPERTY QIWARP_INSTALLED_PROGRAMS ${t})
    endforeach()
  endif()
endfunction()

# The package: qiwarpTargets.cmake, qiwarpConfig.cmake (+ version) and FindTetGen.cmake in
# ${CMAKE_INSTALL_LIBDIR}/cmake/qiwarp, qiwarp.pc in ${CMAKE_INSTALL_LIBDIR}/pkgconfig.
function(qiwarp_install_package)
  if(NOT QIWARP_INSTALL)
    return()
  endif()
  include(CMakePackageConfigHelpers)
  get_property(libs GLOBAL PROPERTY QIWARP_EXPORTED_LIBRARIES)

  # What the exported targets' INTERFACE_LINK_LIBRARIES name, found again by the consumer. Shared
  # libraries keep their PRIVATE dependencies to themselves; static ones carry them as
  # $<LINK_ONLY:...>, so their PkgConfig:: targets must exist in the consumer too.
  set(deps "find_dependency(Threads)\nif(NOT TARGET hwy::hwy)\n  find_dependency(HWY 1.0 CONFIG)\nendif()\n")
  if("qi_design" IN_LIST libs OR "meshfix_vol" IN_LIST libs OR "meshfix_vol_map" IN_LIST libs)
    string(APPEND deps "find_dependency(Eigen3 3.4 NO_MODULE)\n")
  endif()
  if("meshfix_vol" IN_LIST libs)
    string(APPEND deps "find_dependency(CGAL 5.5)\n"
                       "list(PREPEND CMAKE_MODULE_PATH \${CMAKE_CURRENT_LIST_DIR})\n"
                       "find_dependency(TetGen)  # FindTetGen.cmake, installed beside this file\n"
                       "list(POP_FRONT CMAKE_MODULE_PATH)\n")
  endif()
  if(NOT QIWARP_BUILD_SHARED)
    # Every PkgConfig::<PREFIX> a library links, with the module pkg_check_modules() found for it
    # (<PREFIX>_MODULE_NAME, cached by FindPkgConfig, so visible here at the top level).
    set(pc_prefixes "")
    foreach(lib IN LISTS libs)
      get_target_property(items ${lib} LINK_LIBRARIES)
      foreach(item IN LISTS items)
        if(item MATCHES "^PkgConfig::(.+)$")
          list(APPEND pc_prefixes ${CMAKE_MATCH_1})
        endif()
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES pc_prefixes)
    if(pc_prefixes)
      string(APPEND deps "find_dependency(PkgConfig)\n")
    endif()
    foreach(p IN LISTS pc_prefixes)
      if(NOT ${p}_MODULE_NAME)
        message(FATAL_ERROR "qiwarp_install_package: no pkg-config module name for PkgConfig::${p}")
      endif()
      string(APPEND deps "pkg_check_modules(${p} REQUIRED IMPORTED_TARGET ${${p}_MODULE_NAME})\n")
    endforeach()
  endif()
  set(QIWARP_CONFIG_DEPENDENCIES "${deps}")
  list(JOIN libs " " QIWARP_CONFIG_COMPONENTS)

  install(EXPORT qiwarpTargets NAMESPACE qiwarp:: DESTINATION ${QIWARP_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qiwarpConfig.cmake.in
    ${PROJECT_BINARY_DIR}/package/qiwarpConfig.cmake
    INSTALL_DESTINATION ${QIWARP_INSTALL_CMAKEDIR} PATH_VARS QIWARP_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/qiwarpConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/package/qiwarpConfig.cmake
                ${PROJECT_BINARY_DIR}/package/qiwarpConfigVersion.cmake
          DESTINATION ${QIWARP_INSTALL_CMAKEDIR})
  if("meshfix_vol" IN_LIST libs)
    install(FILES ${PROJECT_SOURCE_DIR}/cmake/FindTetGen.cmake DESTINATION ${QIWARP_INSTALL_CMAKEDIR})
  endif()

  # qiwarp.pc (rt_resample, the embedded core), relocatable: the prefix is found from the .pc
  # file's own folder, since `cmake --install --prefix P` may choose the prefix after configuring.
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(QIWARP_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
    set(QIWARP_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
  else()
    file(RELATIVE_PATH up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
    string(REGEX REPLACE "/$" "" up "${up}")
    set(QIWARP_PC_PREFIX "\${pcfiledir}/${up}")
    set(QIWARP_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(QIWARP_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(QIWARP_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/qiwarp.pc.in ${PROJECT_BINARY_DIR}/package/qiwarp.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/package/qiwarp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
