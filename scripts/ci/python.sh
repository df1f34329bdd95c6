#!/usr/bin/env bash
# CI: the Python package (docs/python.md): pip install .[test] into build/py-venv and pytest,
# compared with the quick test build's CLI (scripts/test-python; after scripts/test).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
scripts/test-python
