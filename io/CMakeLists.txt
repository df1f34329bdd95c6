# exoleg_io (exoleg::io): the file readers and writers of exoleg's faces — the one atomic file
# writer (a temporary file and a rename; devices and FIFOs written through), the bounded file
# reader, the one CSV reader and splitter of comma lists, the trajectory CSV, the coefficients
# file of `identify --json` and the JSON of Eigen types. Linked by the command-line tool
# (src/), the fuzzers (fuzz/) and the Python extension (python/). It uses the library
# (include/exoleg) and nlohmann-json, never src/: its failures are its own (io/error.hpp),
# which the CLI's UsageError and RunFailure are.
#   include/io/   the headers, included as "io/NAME.hpp"
#   src/          their definitions
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
if(NOT TARGET exoleg_warnings)
  include("${PROJECT_SOURCE_DIR}/cmake/warnings.cmake")
endif()

add_library(
  exoleg_io STATIC
  src/animation_run.cpp
  src/atomic_file.cpp
  src/bounded_read.cpp
  src/coefficients_file.cpp
  src/csv.cpp
  src/csv_reader.cpp
  src/json.cpp
  src/number.cpp
  src/session_log.cpp
  src/session_reference.cpp)
add_library(exoleg::io ALIAS exoleg_io)
target_include_directories(exoleg_io PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(exoleg_io PUBLIC exoleg::exoleg nlohmann_json::nlohmann_json
                      PRIVATE exoleg::warnings)
# Position independent: the Python extension module links it.
set_target_properties(exoleg_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
