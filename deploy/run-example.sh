#!/usr/bin/env bash
# The README's first command: install packages, build, run the example federation on this host
# (master + every federate as separate processes over Cyclone DDS, loopback only).
# Extra arguments go to `avfed run` (e.g. --dds fastdds, --executive inprocess).
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/setup-debian.sh > /dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j"$(nproc)" > /dev/null
SCENARIO=${AVFED_SCENARIO:-scenarios/tmx3491-example.toml}
[[ -f $SCENARIO ]] || SCENARIO=tests/data/multirate.toml
exec build/bin/avfed run "$SCENARIO" "$@"
