# Consumes an *installed* exoleg: find_package(exoleg CONFIG REQUIRED).
cmake_minimum_required(VERSION 3.21)
project(exoleg_consumer LANGUAGES CXX)
find_package(exoleg 0.1 CONFIG REQUIRED)
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE exoleg::exoleg)
