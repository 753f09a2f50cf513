#!/usr/bin/env bash
# Installs the Debian packages Strata needs that are missing; does nothing when all are present.
# Idempotent: safe to run before every build. Exit status non-zero with a clear message when apt fails.
# `install-deps.sh checked` adds what the checked builds need (clang and its sanitizer and libFuzzer runtimes).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev libopenblas-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libyaml-cpp-dev libcairo2-dev libpcl-dev libcgal-dev libboost-dev libopencv-dev libflann-dev libhnswlib-dev liblz4-dev libspectra-dev
  libjs-three chromium pybind11-dev python3-dev python3-numpy python3-pytest
)
if [[ ${1:-} == checked ]]; then
  PACKAGES+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "strata: installing missing Debian packages: ${missing[*]}" >&2
SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=(sudo); else
    echo "strata: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
if ! "${SUDO[@]}" apt-get update -q >&2; then
  echo "strata: 'apt-get update' failed; install these packages by hand: ${missing[*]}" >&2; exit 1
fi
if ! "${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >&2; then
  echo "strata: 'apt-get install' failed for: ${missing[*]}" >&2; exit 1
fi
