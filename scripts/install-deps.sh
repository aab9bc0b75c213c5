#!/usr/bin/env bash
# Installs the build and test dependencies from Debian 12 packages, and from npm puppeteer-core (the
# experiment page's browser test), the Khronos glTF validator and three.js (the glTF checks).
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libboost-graph-dev nlohmann-json3-dev catch2 libcli11-dev
          libtinygltf-dev libcairo2-dev fonts-dejavu-core libopenmpi-dev openmpi-bin
          python3 python3-dev python3-jsonschema python3-numpy python3-pytest pybind11-dev libjs-three chromium nodejs)
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
# Debian's nodejs comes without npm; other builds of nodejs (NodeSource's) bring their own.
command -v npm >/dev/null || "${as_root[@]}" apt-get install -y -qq --no-install-recommends npm >/dev/null
# Node.js trusts its own CA list; a machine whose system store has more (a proxy's CA) needs them.
(cd "$(dirname "$0")/../tests/browser" &&
    NODE_EXTRA_CA_CERTS=${NODE_EXTRA_CA_CERTS:-/etc/ssl/certs/ca-certificates.crt} npm ci --no-audit --no-fund --loglevel=error)
echo "dependencies installed: ${packages[*]}, and puppeteer-core, gltf-validator and three (tests/browser)"
