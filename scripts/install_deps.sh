#!/usr/bin/env bash
# Installs the Debian 12 packages that Tabor's build, tests and reports need, if any is missing.
# Idempotent: does nothing when all are present. As non-root it prints the exact apt-get line.
# Usage: scripts/install_deps.sh [core|bench|fem|fuzz]...   (default: core)
set -euo pipefail

core=(cmake make g++ libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev
      nlohmann-json3-dev libfmt-dev libeigen3-dev libopenturns-dev libopenmpi-dev openmpi-bin
      slurm-wlm munge libsundials-dev libdeal.ii-dev
      python3 python3-matplotlib python3-numpy python3-scipy)
bench=(lammps liggghts)
fem=(libdeal.ii-dev)   # also in core: `make test` builds and tests the FEM reference
fuzz=(clang libclang-rt-dev)   # libFuzzer targets (fuzz/, scripts/fuzz.sh); the sanitizer job uses g++

want=()
[ $# -eq 0 ] && set -- core
for group in "$@"; do
  case "$group" in
    core)  want+=("${core[@]}") ;;
    bench) want+=("${bench[@]}") ;;
    fem)   want+=("${fem[@]}") ;;
    fuzz)  want+=("${fuzz[@]}") ;;
    *) echo "install_deps.sh: unknown group '$group' (expected core, bench, fem or fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

line="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "Tabor needs these Debian packages: ${missing[*]}" >&2
  echo "Run as root:  $line" >&2
  exit 1
fi
echo "install_deps.sh: installing ${missing[*]}" >&2
apt-get update -q
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
