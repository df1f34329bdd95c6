#!/usr/bin/env bash
# CI: the whole ctest suite, the slow tests included (label `slow`: the end-to-end reproduce,
# the one-hour sessions), under AddressSanitizer + UndefinedBehaviorSanitizer (preset dev), and
# every public header compiled alone: scripts/test --sanitize.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
scripts/test --sanitize
