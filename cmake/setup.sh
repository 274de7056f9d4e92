#!/usr/bin/env bash
# Installs vkmarch's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped, the backports suite is added once.
# Mesa's lavapipe comes from bookworm-backports (Mesa 25), from the same mirror the
# machine's apt sources already use.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev vulkan-validationlayers vulkan-tools glslang-dev glslang-tools
  libglm-dev libglfw3-dev libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev libassimp-dev assimp-testmodels libembree-dev fonts-dejavu-core
  libplplot-dev plplot-driver-cairo
  clang libclang-rt-14-dev
  xvfb x11-apps xdotool ffmpeg libimgui-dev libspirv-cross-c-shared-dev libtbb-dev
  libxxhash-dev libpng-dev slurm-wlm munge
)

if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi

# The mirror URI that serves the main "bookworm" suite, from deb822 or one-line sources.
debian_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk '
      /^[[:space:]]*$/ { if (uri != "" && suites ~ /(^| )bookworm( |$)/) { print uri; exit } uri=""; suites=""; next }
      /^URIs:/   { uri=$2 }
      /^Suites:/ { $1=""; suites=$0 " " }
      END { if (uri != "" && suites ~ /(^| )bookworm( |$)/) print uri }
    ' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ } if ($(i+1) == "bookworm") print $i }' "$f"
  done
}

backports_present() {
  grep -rqsE '(^|[[:space:]])bookworm-backports([[:space:]]|$)' /etc/apt/sources.list /etc/apt/sources.list.d/
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
mesa_version=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
need_mesa=1
case "$mesa_version" in 25.*|26.*|27.*) need_mesa=0 ;; esac

if [ ${#missing[@]} -eq 0 ] && [ $need_mesa -eq 0 ]; then
  echo "setup: all dependencies present (mesa-vulkan-drivers $mesa_version)"
  exit 0
fi

if [ $need_mesa -eq 1 ] && ! backports_present; then
  mirror=$(debian_mirror | head -n 1)
  if [ -z "$mirror" ]; then
    echo "setup: no apt source serves Debian 'bookworm'; cannot add bookworm-backports" >&2
    exit 1
  fi
  echo "setup: adding bookworm-backports from $mirror"
  printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$mirror" | $SUDO tee /etc/apt/sources.list.d/vkmarch-backports.sources >/dev/null
fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ $need_mesa -eq 1 ]; then
  echo "setup: installing mesa-vulkan-drivers from bookworm-backports"
  $SUDO apt-get install -y -q --no-install-recommends -t bookworm-backports mesa-vulkan-drivers
fi
echo "setup: done (mesa-vulkan-drivers $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers))"
