#!/usr/bin/env bash
# Installs every Debian package framegraph needs. Idempotent: a no-op when all are present.
# (chromium: a test opens fg bench's report.html in it, headless.)
# `--sanitize` adds what tools/sanitize.sh needs (clang and libFuzzer, the glTF test models).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libstb-dev libtinygltf-dev libtinyexr-dev
  chromium
)
if [ "${1:-}" = "--sanitize" ]; then
  packages+=(clang-15 libfuzzer-15-dev zlib1g-dev assimp-testmodels)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
