# shellcheck shell=bash
# Shared by scripts/test and scripts/demo (sourced, not run).

# Debian 12 packages needed to build and test scanrast.
SCANRAST_PACKAGES=(
  cmake
  g++
  clang
  pkgconf
  libglm-dev
  libopenimageio-dev
  openimageio-tools
  doctest-dev
  libbenchmark-dev
  libcli11-dev
  fonts-dejavu-core
  libtinyobjloader-dev
  libtinygltf-dev
  libstb-dev
  nlohmann-json3-dev
  assimp-testmodels
)

scanrast_log() {
  printf '==> %s\n' "$*" >&2
}

# Installs whichever of SCANRAST_PACKAGES is missing (apt-get, Debian 12).
scanrast_install_packages() {
  if ! command -v dpkg >/dev/null 2>&1; then
    scanrast_log "dpkg not found: not a Debian system, assuming dependencies are installed"
    return 0
  fi

  local missing=() pkg
  for pkg in "${SCANRAST_PACKAGES[@]}"; do
    if ! dpkg -s "$pkg" 2>/dev/null | grep -q '^Status: install ok installed'; then
      missing+=("$pkg")
    fi
  done
  if ((${#missing[@]} == 0)); then
    return 0
  fi

  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    sudo=(sudo)
  fi
  scanrast_log "installing missing packages: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y --no-install-recommends "${missing[@]}"
}
