#!/usr/bin/env bash
# The three ways to consume exoleg, each built and run from scratch:
#   1. installed CMake package: cmake --install, then find_package(exoleg CONFIG REQUIRED);
#   2. add_subdirectory(exoleg) from a parent project (which builds none of exoleg's tests,
#      tools or benchmarks);
#   3. pkg-config (exoleg.pc).
# The core is configured without SUNDIALS, as a user without it would.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"

echo "-- 1. install + find_package"
cmake -S "$root" -B "$work/core" -G Ninja -DCMAKE_BUILD_TYPE=Release -DEXOLEG_WITH_SUNDIALS=OFF \
  -DEXOLEG_BUILD_TOOLS=OFF -DEXOLEG_INSTALL=ON -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
cmake --build "$work/core" >/dev/null
cmake --install "$work/core" >/dev/null
test -f "$prefix/share/exoleg/cmake/exolegConfig.cmake"
test -f "$prefix/share/exoleg/cmake/exolegConfigVersion.cmake"
test -f "$prefix/share/pkgconfig/exoleg.pc"
test -f "$prefix/include/exoleg/exoleg.hpp"
cmake -S "$root/tests/package/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
# A request for another major version must be refused (SameMajorVersion).
cat > "$work/version-check.cmake" <<CM
cmake_minimum_required(VERSION 3.21)
set(PACKAGE_FIND_VERSION 1.0)
set(PACKAGE_FIND_VERSION_MAJOR 1)
include("$prefix/share/exoleg/cmake/exolegConfigVersion.cmake")
if(PACKAGE_VERSION_COMPATIBLE)
  message(FATAL_ERROR "exoleg 0.x claims to satisfy a request for 1.0")
endif()
CM
cmake -P "$work/version-check.cmake"

echo "-- 2. add_subdirectory"
cmake -S "$root/tests/package/parent" -B "$work/parent" -G Ninja \
  -DEXOLEG_SOURCE_DIR="$root" >/dev/null
cmake --build "$work/parent" >/dev/null
"$work/parent/consumer"
if find "$work/parent" -type f -perm -u+x -name 'exoleg*' | grep -q .; then
  echo "add_subdirectory built exoleg's own executables:" >&2
  find "$work/parent" -type f -perm -u+x -name 'exoleg*' >&2
  exit 1
fi

echo "-- 3. pkg-config"
export PKG_CONFIG_PATH="$prefix/share/pkgconfig"
pkg-config --exists --print-errors exoleg
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra -Werror $(pkg-config --cflags exoleg) \
  "$root/tests/package/consumer.cpp" -o "$work/pc-consumer"
"$work/pc-consumer"
echo "-- package checks passed"
