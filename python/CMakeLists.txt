# The Python extension exoleg._core (nanobind), built only when scikit-build-core drives the
# build (pip install . / pip wheel .: pyproject.toml). It binds the library (include/exoleg)
# and the io target (io/: the file readers and writers), nothing of the CLI (src/): one file per
# part of the library (python/src/*.cpp), docs/python.md "How the package is built".
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG REQUIRED)
if(NOT TARGET exoleg_warnings)
  include("${PROJECT_SOURCE_DIR}/cmake/warnings.cmake")
endif()
if(NOT COMMAND exoleg_use_instances)
  include("${PROJECT_SOURCE_DIR}/cmake/instances.cmake")
endif()

file(GLOB binding_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# NOMINSIZE: -O2, not nanobind's default -Os, under which GCC leaves the batched dynamics
# (dynamics/batch.hpp) five times slower (14 instead of 2.5 ns a state on AVX-512: measured,
# docs/benchmarks.md, "Batches"); the size grows a little.
nanobind_add_module(_core NB_STATIC NOMINSIZE ${binding_sources})
target_link_libraries(_core PRIVATE exoleg::exoleg exoleg::io exoleg::warnings)
if(TARGET exoleg::cvode)
  target_link_libraries(_core PRIVATE exoleg::cvode)
endif()
# The heavy analysis/CARE templates compiled once (cmake/instances.cmake), the double ones
# alone: the package never instantiates them for float.
exoleg_use_instances(_core DOUBLE_ONLY)
# nanobind's own sources are not exoleg's: its headers as system headers for our warnings.
get_target_property(nb_inc nanobind-static INTERFACE_INCLUDE_DIRECTORIES)
if(nb_inc)
  target_include_directories(_core SYSTEM PRIVATE ${nb_inc})
endif()
install(TARGETS _core LIBRARY DESTINATION exoleg COMPONENT python)
# The figures' one source (scripts/): animate() and identify(plot=) draw with them.
install(FILES "${PROJECT_SOURCE_DIR}/scripts/animate_leg.py"
              "${PROJECT_SOURCE_DIR}/scripts/plot_identification.py"
        DESTINATION exoleg COMPONENT python)

# Type stubs (.pyi) from nanobind's stub generator, and the PEP 561 marker.
nanobind_add_stub(
  _core_stub
  MODULE _core
  OUTPUT _core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:_core>
  DEPENDS _core MARKER_FILE py.typed)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/_core.pyi" "${CMAKE_CURRENT_BINARY_DIR}/py.typed"
        DESTINATION exoleg COMPONENT python)
