#!/usr/bin/env bash
# The README's test command: install packages, build, run every CTest test.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
# The libFuzzer harnesses (clang, ASan + UBSan) in their own build; CTest's fuzz_smoke runs each
# for a few seconds (fuzz/run.sh BUILD SECONDS runs them longer).
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DAVFED_FUZZ=ON -DBUILD_TESTING=OFF -DAVFED_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target avfed_fuzzers
# The official MCAP reader for the recording check (tests/node; skipped by CTest if absent).
if command -v npm > /dev/null && [[ ! -d tests/node/node_modules ]]; then
  (cd tests/node && npm ci --no-audit --no-fund --loglevel=error) || echo "warning: npm ci failed; the Node MCAP check will be skipped"
fi
# Federation tests start many processes on 2 cores: run them one at a time.
ctest --test-dir build --output-on-failure -j1 "$@"
