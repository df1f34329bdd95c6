# Install the headers, the exported target, a package config + version file and a .pc file.
# Header-only and architecture independent: everything goes under share/ (datadir).
include(CMakePackageConfigHelpers)

set(EXOLEG_CONFIG_DIR "${CMAKE_INSTALL_DATADIR}/exoleg/cmake"
    CACHE STRING "Install directory of exoleg's CMake package files")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS exoleg EXPORT exolegTargets)
install(EXPORT exolegTargets NAMESPACE exoleg:: DESTINATION "${EXOLEG_CONFIG_DIR}")

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/exolegConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/exolegConfig.cmake" INSTALL_DESTINATION "${EXOLEG_CONFIG_DIR}")
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/exolegConfigVersion.cmake" COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/exolegConfig.cmake"
              "${PROJECT_BINARY_DIR}/exolegConfigVersion.cmake"
        DESTINATION "${EXOLEG_CONFIG_DIR}")

# pkg-config: the include directory is relative to the prefix the .pc file is found under.
configure_file("${PROJECT_SOURCE_DIR}/cmake/exoleg.pc.in" "${PROJECT_BINARY_DIR}/exoleg.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/exoleg.pc" DESTINATION "${CMAKE_INSTALL_DATADIR}/pkgconfig")
