#!/usr/bin/env bash
# CI: `exoleg export` against the real loaders (docs/export.md). Builds the tool (preset test;
# a no-op after scripts/test), sets up Pinocchio and MuJoCo from PyPI in the venv of
# scripts/bench-peers, and runs scripts/ci/export/check_peers.py: for seven subjects (the
# paper's three, a bare child leg, every override, two 3-link legs) urdfdom's check_urdf, Pinocchio and MuJoCo
# load the files without a message, and crba/rnea and mj_fullM/qfrc_bias/qfrc_passive equal
# exoleg's M(q), c + G and -B qd at random states to 1e-10 relative (and MuJoCo's forward
# dynamics exoleg's, inside the range of motion).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
scripts/setup-deps core sim test export
cmake --preset test >/dev/null
cmake --build --preset test --target exoleg_cli
venv="$(scripts/bench-peers)"
work="build/ci-export"
rm -rf "$work"
mkdir -p "$work"
"$venv/bin/python" scripts/ci/export/check_peers.py "$PWD/build/test/src/exoleg" "$work"
