#!/usr/bin/env bash
# Installs the build and test dependencies from Debian 12 packages.
set -euo pipefail
packages=(cmake g++ make libeigen3-dev libboost-graph-dev nlohmann-json3-dev catch2 libcli11-dev libpng-dev
          python3 python3-jsonschema python3-numpy)
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
echo "dependencies installed: ${packages[*]}"
