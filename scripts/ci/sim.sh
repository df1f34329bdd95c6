#!/usr/bin/env bash
# CI check of the simulation area:
#  1. the core package configures, builds (with the tool) and installs with
#     EXOLEG_WITH_SUNDIALS=OFF, installs no cvode component, and its tool falls back to RK4;
#  2. a configure that does not name EXOLEG_WITH_SUNDIALS turns it on when SUNDIALS is found,
#     and says so; a plain `cmake -S . -B build` is Release with the tool and CVODE (the build
#     of scripts/run); the installed package then provides find_package(exoleg COMPONENTS
#     cvode), and a consumer built against the *installed* exoleg::cvode runs a CVODE simulation.
# Runs from the repository root after scripts/setup-deps.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
work="build/ci-sim"
rm -rf "$work"
mkdir -p "$work"

echo "-- sim: core package without SUNDIALS"
# Unoptimized, without debug information, with clang 14 (half GCC's time on these templates):
# this stage checks what the build contains, and this build of the tool should cost as little
# as it can (GCC builds the tool in the bare root's scripts/run, scripts/ci/bare-root.sh).
cmake -S . -B "$work/nosundials" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g0 \
  -DCMAKE_CXX_COMPILER=clang++-14 \
  -DEXOLEG_WITH_SUNDIALS=OFF -DEXOLEG_WARNINGS_AS_ERRORS=ON -DCMAKE_INSTALL_PREFIX="$PWD/$work/prefix-core" >/dev/null
cmake --build "$work/nosundials" -j2
cmake --install "$work/nosundials" >/dev/null
if ls "$work"/prefix-core/share/exoleg/cmake | grep -q cvode; then
  echo "sim: the core install contains cvode files" >&2
  exit 1
fi
# The build tree's tool (cmake/install-rules.cmake runs before src/ defines exoleg_cli, so the
# tool is not installed yet).
exo="$work/nosundials/src/exoleg"
[ -f "$work/prefix-core/share/exoleg/plot_figures.py" ] || { echo "sim: plot script not installed" >&2; exit 1; }
"$exo" simulate --height 1.9 --mass 90 --t-end 1 --dt-out 0.5 --stats > "$work/rk4.csv" 2> "$work/rk4.json"
grep -q '"method":"rk4"' "$work/rk4.json"
[ "$(wc -l < "$work/rk4.csv")" -eq 4 ]
set +e
"$exo" simulate --height 1.9 --mass 90 --integrator cvode-bdf > /dev/null 2> "$work/no-cvode.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "sim: cvode-bdf without SUNDIALS exited $rc, expected 2" >&2; exit 1; }
grep -q "without SUNDIALS" "$work/no-cvode.err"

echo "-- sim: a configure without EXOLEG_WITH_SUNDIALS finds SUNDIALS and enables cvode"
cmake -S . -B "$work/withsundials" -G Ninja -DCMAKE_BUILD_TYPE=Release -DEXOLEG_BUILD_TOOLS=OFF \
  -DCMAKE_INSTALL_PREFIX="$PWD/$work/prefix-cvode" >"$work/withsundials.log"
grep -q '^EXOLEG_WITH_SUNDIALS:BOOL=ON$' "$work/withsundials/CMakeCache.txt" ||
  { echo "sim: SUNDIALS is installed but a plain configure left cvode off" >&2; exit 1; }
grep -q 'exoleg: integrators: rk4, cvode (SUNDIALS 6\.' "$work/withsundials.log" ||
  { echo "sim: the configure output does not name the cvode backend:" >&2; cat "$work/withsundials.log" >&2; exit 1; }
grep -q 'exoleg: integrators: rk4; cvode off' <(cmake -S . -B "$work/nosundials" 2>&1) ||
  { echo "sim: the configure output of the core build does not say cvode is off" >&2; exit 1; }

echo "-- sim: a user's plain configure (cmake -S . -B build) is scripts/run's build"
# No generator, no build type, no option: Release, the tool, CVODE, no tests (prelude.cmake).
cmake -S . -B "$work/plain" >"$work/plain.log"
for want in CMAKE_BUILD_TYPE:STRING=Release EXOLEG_WITH_SUNDIALS:BOOL=ON \
            EXOLEG_BUILD_TOOLS:BOOL=ON EXOLEG_DEVELOPER_MODE:BOOL=OFF; do
  grep -q "^$want\$" "$work/plain/CMakeCache.txt" ||
    { echo "sim: a plain configure did not give $want" >&2; exit 1; }
done
[ ! -e "$work/plain/tests" ] && [ ! -e "$work/plain/bench" ] ||
  { echo "sim: a plain configure set up the tests or the benchmarks" >&2; exit 1; }

echo "-- sim: installed exoleg::cvode component"
cmake --build "$work/withsundials" -j2
cmake --install "$work/withsundials" >/dev/null
cmake -S scripts/ci/consumer_cvode -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PWD/$work/prefix-cvode" >/dev/null
cmake --build "$work/consumer" -j2
"$work/consumer/exoleg_cvode_consumer"
echo "-- sim: all checks passed"
