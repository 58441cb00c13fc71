# Install rules, the CMake package (installed and build tree) and the pkg-config file.
# Included from the top-level CMakeLists.txt when FOPTSMC_INSTALL is ON (not under SKBUILD,
# whose layout is the Python package's).
include(CMakePackageConfigHelpers)

set(FOPTSMC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/foptsmc CACHE STRING
    "Where foptsmcConfig.cmake is installed, relative to the prefix")
mark_as_advanced(FOPTSMC_CMAKE_DIR)

install(TARGETS foptsmc foptsmc_static EXPORT foptsmcTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/csrc/include/foptsmc.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# find_package(foptsmc CONFIG): foptsmc::foptsmc (shared), foptsmc::foptsmc_static.
install(EXPORT foptsmcTargets NAMESPACE foptsmc:: DESTINATION ${FOPTSMC_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/foptsmcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/foptsmcConfig.cmake
  INSTALL_DESTINATION ${FOPTSMC_CMAKE_DIR})
# 0.x: a minor release may change the ABI.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/foptsmcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/foptsmcConfig.cmake
              ${PROJECT_BINARY_DIR}/foptsmcConfigVersion.cmake
        DESTINATION ${FOPTSMC_CMAKE_DIR})

# The same package from the build tree: -Dfoptsmc_DIR=<this build folder>.
export(EXPORT foptsmcTargets NAMESPACE foptsmc::
       FILE ${PROJECT_BINARY_DIR}/foptsmcTargets.cmake)

# pkg-config: relocatable (paths relative to the .pc file), so `cmake --install --prefix`
# may choose the prefix after configuration.
set(_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(FOPTSMC_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
  set(_pc_dir ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig)
  set(FOPTSMC_PC_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR})
  set(FOPTSMC_PC_INCLUDEDIR ${CMAKE_INSTALL_FULL_INCLUDEDIR})
else()
  # ${pcfiledir}/../.. for lib/pkgconfig, one more .. per component of a deeper libdir.
  string(REGEX REPLACE "[^/]+" ".." _up "${_pc_dir}")
  set(FOPTSMC_PC_PREFIX "\${pcfiledir}/${_up}")
  set(FOPTSMC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(FOPTSMC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
set(FOPTSMC_PC_LIBS_PRIVATE "-l${FOPTSMC_CXX_RUNTIME} -lm${FOPTSMC_PC_EXCLUDE_LIBS}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/foptsmc.pc.in ${PROJECT_BINARY_DIR}/foptsmc.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/foptsmc.pc DESTINATION ${_pc_dir})
