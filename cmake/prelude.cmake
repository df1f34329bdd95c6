# In-source builds mix build outputs with the sources: refuse them.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported; use a preset: cmake --preset dev")
endif()
include(GNUInstallDirs)
