#!/usr/bin/env bash
# Installs every Debian 12 package avfed's build, tests and benchmarks need. Idempotent.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config python3
  cyclonedds-dev cyclonedds-tools iceoryx libiceoryx-binding-c-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  libeigen3-dev libgtest-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libspdlog-dev libxxhash-dev libzstd-dev zlib1g-dev
  libgeographiclib-dev
  iproute2 iptables libnetfilter-queue-dev procps tcpdump libssl-dev openssl
  systemd python3-yaml
  clang libclang-rt-14-dev
  nodejs
)
# npm runs `npm ci` in tests/node (the @mcap/core check of recordings, CTest label record): Debian's
# npm package, unless the installed nodejs already bundles npm (NodeSource builds do).
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "avfed: all build and test packages are installed"
