#!/usr/bin/env bash
# CI stage: build the libFuzzer harnesses (fuzz/, preset fuzz: clang-14, ASan + UBSan) and run
# each for a bounded time (FUZZ_SECONDS, default 15 s; twelve harnesses, two at a time on two
# cores), failing on any crash, sanitizer report or broken contract. The seed is fixed
# (FUZZ_SEED, default 1): a run with libFuzzer's random seed found the leg_chain harness's too
# tight float tolerance in CI after 2 x 10^5 executions and not in 4.5 x 10^6 locally, and a
# stage that fails at random blocks every change. New ground is the longer local run's job:
# scripts/fuzz --minutes N (a new seed each run).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
FUZZ_SEED=${FUZZ_SEED:-1} FUZZ_SECONDS=${FUZZ_SECONDS:-15} scripts/fuzz
