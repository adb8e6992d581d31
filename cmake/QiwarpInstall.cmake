# Installation helpers shared by every folder that installs something (GNUInstallDirs layout).
#
# qiwarp_install_rpath(TARGET DESTINATION): the target, installed into DESTINATION (relative to the
# prefix, e.g. ${CMAKE_INSTALL_BINDIR} or ${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0), finds qiwarp's
# shared libraries in ${CMAKE_INSTALL_LIBDIR} through an $ORIGIN-relative RPATH, so an installed
# tree works from any prefix without LD_LIBRARY_PATH.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(qiwarp_install_rpath target destination)
  file(RELATIVE_PATH rel "/${destination}" "/${CMAKE_INSTALL_LIBDIR}")
  if(rel STREQUAL "")
    set(rel ".")
  endif()
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/${rel}")
endfunction()
