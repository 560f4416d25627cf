# Install and export rules: the libraries, the s4c program, the public headers, the data
# (models, scenario files, plot scripts) and the CMake package, so that
#   find_package(s4c 0.1 REQUIRED)
#   target_link_libraries(my_program PRIVATE s4c::core s4c::urdf s4c::io)
# works against `cmake --install build --prefix P` (with CMAKE_PREFIX_PATH=P). Installed
# layout:
#   bin/s4c, bin/s4c-view (the live viewer, when built: viewer/CMakeLists.txt installs it)
#   lib/libs4c_*.a, lib/cmake/s4c/{s4cConfig,s4cConfigVersion,s4cTargets}.cmake
#   include/s4c/{controller,sim,scenarios,hw}/...h
#   share/s4c/{models,scenarios,scripts}/   (found by the programs relative to bin/)
# The build-only helpers (s4c_warnings, s4c_mujoco) are not exported: the libraries link them
# as $<BUILD_INTERFACE:...>, and s4cConfig.cmake finds MuJoCo itself (as s4c::mujoco).
include(CMakePackageConfigHelpers)

set(S4C_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/s4c)
set(s4c_exported core urdf ident io sim scenarios hw)
foreach(part ${s4c_exported})
  set_target_properties(s4c_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
list(TRANSFORM s4c_exported PREPEND s4c_)

install(TARGETS ${s4c_exported} s4c EXPORT s4cTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT s4cTargets NAMESPACE s4c:: DESTINATION ${S4C_INSTALL_CMAKEDIR})

# Public headers keep the include names they have in the build tree (<s4c/controller/...>).
# hw/barrett/ is left out: its library (the optional libbarrett backend) is not installed.
foreach(part controller sim scenarios hw)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${part}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/s4c/${part}
          FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "barrett" EXCLUDE)
endforeach()

# Data: what the programs read at run time.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${S4C_INSTALL_DATADIR}/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${S4C_INSTALL_DATADIR}/scenarios
        FILES_MATCHING PATTERN "*.yaml" PATTERN "cli" EXCLUDE)
file(GLOB s4c_plot_scripts ${PROJECT_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${s4c_plot_scripts} DESTINATION ${S4C_INSTALL_DATADIR}/scripts)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/s4cConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/s4cConfig.cmake
                              INSTALL_DESTINATION ${S4C_INSTALL_CMAKEDIR}
                              PATH_VARS S4C_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/s4cConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/s4cConfig.cmake ${PROJECT_BINARY_DIR}/s4cConfigVersion.cmake
        DESTINATION ${S4C_INSTALL_CMAKEDIR})
