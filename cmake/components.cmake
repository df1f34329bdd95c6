# Optional components of exoleg. Included by the top-level CMakeLists.txt (OPTIONAL), before
# install-rules.cmake.
#
# exoleg::cvode: the SUNDIALS CVODE backend of simulate() (include/exoleg/sim/cvode.hpp),
# header-only like the rest, linking SUNDIALS 6.4's CVODE, serial vector, dense matrix and dense
# linear solver. With EXOLEG_WITH_SUNDIALS (by default when SUNDIALS is found; the dev and release
# presets require it); the core package configures, builds and installs without SUNDIALS.
if(EXOLEG_WITH_SUNDIALS)
  find_package(SUNDIALS 6.4 CONFIG REQUIRED)

  add_library(exoleg_cvode INTERFACE)
  add_library(exoleg::cvode ALIAS exoleg_cvode)
  set_target_properties(exoleg_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(
    exoleg_cvode INTERFACE exoleg::exoleg SUNDIALS::cvode SUNDIALS::nvecserial
                           SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
  # sim/integrator.hpp offers the CVODE kinds exactly where this is defined (installed too).
  target_compile_definitions(exoleg_cvode INTERFACE EXOLEG_WITH_CVODE=1)

  if(EXOLEG_INSTALL)
    # Same cache entry as install-rules.cmake (the first definition wins; both agree).
    set(EXOLEG_CONFIG_DIR "${CMAKE_INSTALL_DATADIR}/exoleg/cmake"
        CACHE STRING "Install directory of exoleg's CMake package files")
    install(TARGETS exoleg_cvode EXPORT exolegCvodeTargets)
    install(
      EXPORT exolegCvodeTargets
      NAMESPACE exoleg::
      FILE exoleg-cvode-targets.cmake
      DESTINATION "${EXOLEG_CONFIG_DIR}")
    # find_package(exoleg COMPONENTS cvode) includes this file (exolegConfig.cmake.in).
    install(FILES "${PROJECT_SOURCE_DIR}/cmake/exoleg-cvode.cmake"
            DESTINATION "${EXOLEG_CONFIG_DIR}")
  endif()
endif()

# Which integrators this build has, in the configure output.
if(EXOLEG_WITH_SUNDIALS)
  message(STATUS "exoleg: integrators: rk4, cvode (SUNDIALS ${SUNDIALS_VERSION})")
elseif(DEFINED SUNDIALS_FOUND AND NOT SUNDIALS_FOUND)
  message(STATUS "exoleg: integrators: rk4; cvode off (SUNDIALS 6.4 not found; Debian: "
                 "libsundials-dev, then reconfigure with -DEXOLEG_WITH_SUNDIALS=ON)")
else()
  message(STATUS "exoleg: integrators: rk4; cvode off (EXOLEG_WITH_SUNDIALS=OFF)")
endif()
