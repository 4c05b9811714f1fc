#!/usr/bin/env bash
# The whole test suite, Rust and Python, in one command (README "Set up", command 2).
# Builds and installs the package with its test extra into ./.venv unless a virtualenv is active.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${VIRTUAL_ENV:-}" ]; then
    [ -x .venv/bin/python ] || "${PYTHON:-python3}" -m venv .venv
    # shellcheck disable=SC1091
    . .venv/bin/activate
fi

echo "== installing medialmark[test] (release build of the extension)"
python -m pip install --quiet --disable-pip-version-check ".[test]"

echo "== Rust tests (no Python needed)"
cargo test --quiet

echo "== Python tests"
python -m pytest -q
