# A project that uses the *installed* exoleg with its cvode component (scripts/ci/sim.sh).
cmake_minimum_required(VERSION 3.21)
project(exoleg_cvode_consumer LANGUAGES CXX)
find_package(exoleg 0.1 REQUIRED COMPONENTS cvode)
add_executable(exoleg_cvode_consumer main.cpp)
target_link_libraries(exoleg_cvode_consumer PRIVATE exoleg::cvode)
