# In-source builds mix build outputs with the sources: refuse them.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported; use a preset: cmake --preset release")
endif()
include(GNUInstallDirs)

# A plain `cmake -S . -B build` (no build type, one-configuration generator) builds the tool
# optimised, as scripts/run does: an unoptimised tool takes minutes for `exoleg reproduce`.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE
   AND NOT CMAKE_CROSSCOMPILING)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release unless given)" FORCE)
  message(STATUS "exoleg: no CMAKE_BUILD_TYPE given: Release")
endif()
