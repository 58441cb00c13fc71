# The C package inside the Python wheel (included under SKBUILD): for a C or C++ program
# built against a pip-installed foptsmc, as Pinocchio's wheel does it.
#   foptsmc/lib/cmake/foptsmc/foptsmcConfig.cmake   find_package(foptsmc CONFIG) with
#       CMAKE_PREFIX_PATH=<site-packages>/foptsmc: foptsmc::foptsmc (libfoptsmc.so)
#   foptsmc/lib/pkgconfig/foptsmc.pc                PKG_CONFIG_PATH=<that folder>
# Both are relocatable (paths relative to themselves).  `foptsmc c-config` prints the
# folders.  The static library is not in the wheel (build from source for it).
include(CMakePackageConfigHelpers)
set(_wheel_cmake foptsmc/lib/cmake/foptsmc)
install(EXPORT foptsmcTargets NAMESPACE foptsmc:: DESTINATION ${_wheel_cmake})
file(WRITE ${PROJECT_BINARY_DIR}/wheel/foptsmcConfig.cmake
"# CMake package of the foptsmc runtime inside the Python package (C API: foptsmc.h).
#   find_package(foptsmc CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE foptsmc::foptsmc)   # foptsmc/libfoptsmc.so
# The library has no dependency to find.  Programs get an rpath to the package folder
# from CMake's build tree; an installed program needs it too (or LD_LIBRARY_PATH).
include(\"\${CMAKE_CURRENT_LIST_DIR}/foptsmcTargets.cmake\")
")
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wheel/foptsmcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wheel/foptsmcConfig.cmake
              ${PROJECT_BINARY_DIR}/wheel/foptsmcConfigVersion.cmake
        DESTINATION ${_wheel_cmake})
set(FOPTSMC_PC_PREFIX "\${pcfiledir}/../..")
set(FOPTSMC_PC_LIBDIR "\${prefix}")
set(FOPTSMC_PC_INCLUDEDIR "\${prefix}/include")
# The package folder is not on the loader's path: the rpath goes with the link flags.
set(FOPTSMC_PC_LIBS_EXTRA " -Wl,-rpath,\${libdir}")
set(FOPTSMC_PC_LIBS_PRIVATE "-lm")
configure_file(${PROJECT_SOURCE_DIR}/cmake/foptsmc.pc.in ${PROJECT_BINARY_DIR}/wheel/foptsmc.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/wheel/foptsmc.pc DESTINATION foptsmc/lib/pkgconfig)
