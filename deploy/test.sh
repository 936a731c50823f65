#!/usr/bin/env bash
# The README's test command: install packages, build, run every CTest test.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
# Federation tests start many processes on 2 cores: run them one at a time.
ctest --test-dir build --output-on-failure -j1 "$@"
