#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Set up, build (with tests) and run the whole test suite. Exit status 0 only if all pass.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tools/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
