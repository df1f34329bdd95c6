#!/usr/bin/env bash
# CI stage: build the libFuzzer harnesses (fuzz/, preset fuzz: clang-14, ASan + UBSan) and run
# each for a bounded time (FUZZ_SECONDS, default 15 s; twelve harnesses, two at a time on two
# cores), failing on any crash, sanitizer report or broken contract. The longer local run: scripts/fuzz --minutes N.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
FUZZ_SECONDS=${FUZZ_SECONDS:-15} scripts/fuzz
