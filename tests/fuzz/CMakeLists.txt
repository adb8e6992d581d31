# Fuzz targets, one per parser of outside data: fuzz_<parser> from <parser>_fuzz.cpp with its
# seeds in corpus/<parser>/ (cmake/QiwarpFuzz.cmake: libFuzzer binaries in the fuzz preset,
# corpus-replay tests fuzz.<parser> (label fuzz) in the default build). docs/fuzzing.md.
include(QiwarpFuzz)

# rt_resample's readers: calibration files (one target per syntax parse_calibration detects),
# --remap map files, the command-line grammar.
foreach(syntax yaml json xml ros)
  qiwarp_add_fuzz_target(calib_${syntax} SOURCES calib_${syntax}_fuzz.cpp LIBS rt_resample)
endforeach()
qiwarp_add_fuzz_target(map_file SOURCES map_file_fuzz.cpp LIBS rt_resample)
qiwarp_add_fuzz_target(cli SOURCES cli_fuzz.cpp LIBS rt_resample)

if(QIWARP_BUILD_PLATFORM)
  # Still images (platform::read_image_memory: the readers of read_image).
  foreach(format png pnm pfm jpeg)
    qiwarp_add_fuzz_target(${format} SOURCES ${format}_fuzz.cpp LIBS rt_platform)
  endforeach()
  # Y4M files and the capture formats' frame decoder.
  qiwarp_add_fuzz_target(y4m SOURCES y4m_fuzz.cpp LIBS rt_platform_core)
  qiwarp_add_fuzz_target(mjpeg SOURCES mjpeg_fuzz.cpp LIBS rt_platform_core)
  qiwarp_add_fuzz_target(yuv SOURCES yuv_fuzz.cpp LIBS rt_platform_core)
endif()

# The mesh parsers' targets (OFF, OBJ, PLY, STL, the tet-mesh readers of --check): fuzzmesh's file.
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_targets.cmake OPTIONAL)
