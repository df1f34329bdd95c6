# The cvode component of the installed exoleg package: find_package(exoleg COMPONENTS cvode)
# includes this file after exolegTargets.cmake. It needs SUNDIALS 6.4 (Debian: libsundials-dev).
include(CMakeFindDependencyMacro)
find_dependency(SUNDIALS 6.4 CONFIG)
include("${CMAKE_CURRENT_LIST_DIR}/exoleg-cvode-targets.cmake")
