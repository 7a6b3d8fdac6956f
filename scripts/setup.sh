#!/usr/bin/env bash
# Installs every Debian package upright's build, tests and tools need.
# Run as root (or with sudo available); a no-op when everything is present.
set -euo pipefail

packages=(
  # compilers and build tools
  build-essential cmake pkg-config git ca-certificates
  # host libraries
  libeigen3-dev libsimbody-dev coinor-libipopt-dev libyaml-cpp-dev
  libkainjow-mustache-dev libcli11-dev libfmt-dev libgtest-dev libssl-dev
  # AVR toolchain, simulator and flashing
  gcc-avr avr-libc binutils-avr simavr libsimavr-dev libelf-dev
  avrdude arduino-core-avr
  # the report test: headless Chromium renders report.html, libpng decodes the screenshot
  chromium fonts-liberation libpng-dev
  # campaign engines: GNU parallel (shards on this machine or over ssh), and
  # Slurm with munge (the engine's test starts a single-node cluster of its own)
  parallel slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then as_root=(sudo); else
    echo "setup: need root to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
