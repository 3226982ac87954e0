#!/usr/bin/env bash
# Installs what the project needs and is quick when everything is present:
#  - Debian packages (only the missing ones, one apt-get call);
#  - the pinned MuJoCo wheel from PyPI, unpacked into .deps/mujoco-<version>.
# The MuJoCo version is pinned in exactly one place: cmake/mujoco.version.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
version="$(tr -d ' \n' < "$root/cmake/mujoco.version")"
deps="$root/.deps"
mujoco_dir="$deps/mujoco-$version"

say() { echo "setup: $*" >&2; }

# ---- Debian packages -------------------------------------------------------
packages=(
  build-essential cmake pkg-config python3 python3-pip
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libosmesa6-dev ffmpeg gnuplot-nox libyaml-cpp-dev slurm-wlm libreaderwriterqueue-dev
  clang libclang-rt-14-dev  # clang and its libFuzzer runtime, for the fuzz targets (fuzz/)
  xvfb x11-apps  # a virtual display and xwd, for the MuJoCo viewer's test (tests/python_test.sh)
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then sudo_cmd=(sudo); else
      say "missing Debian packages and not root (no sudo): ${missing[*]}"; exit 1; fi
  fi
  say "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# ---- The arm64 target (scripts/build_arm64.sh): optional ---------------------
# The cross compiler, qemu to try its programs here (and `file`, which the test
# asks), and the target's libraries crane-deploy links, from Debian multiarch;
# with them come libc6:arm64 and libstdc++6:arm64, which qemu runs it with.
# yaml-cpp's development package is not Multi-Arch: same (installing it for
# arm64 removes the host's), so it is unpacked into .deps/aarch64-linux-gnu
# instead. When apt cannot provide them, only the arm64 build and its test are
# skipped, and say why.
arm64_packages=(g++-aarch64-linux-gnu qemu-user-static file libfmt-dev:arm64 libyaml-cpp0.7:arm64)
arm64_dir="$deps/aarch64-linux-gnu"
arm64_missing=()
for p in "${arm64_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then arm64_missing+=("$p"); fi
done
if [ ${#arm64_missing[@]} -gt 0 ] || [ ! -f "$arm64_dir/.complete" ]; then
  if [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null; then sudo_cmd=(sudo); else sudo_cmd=(); fi
  export DEBIAN_FRONTEND=noninteractive
  if [ ${#arm64_missing[@]} -gt 0 ]; then
    say "installing the arm64 cross build's packages: ${arm64_missing[*]}"
    { dpkg --print-foreign-architectures | grep -qx arm64 || "${sudo_cmd[@]}" dpkg --add-architecture arm64; } &&
      "${sudo_cmd[@]}" apt-get update -qq &&
      "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${arm64_missing[@]}" >/dev/null ||
      say "could not install ${arm64_missing[*]}: the arm64 build and its test are skipped"
  fi
  if dpkg-query -W -f='${Status}' libyaml-cpp0.7:arm64 2>/dev/null | grep -q "install ok installed"; then
    yaml_version="$(dpkg-query -W -f='${Version}' libyaml-cpp0.7:arm64)"
    tmp_arm64="$(mktemp -d)"
    if (cd "$tmp_arm64" && apt-get download -qq "libyaml-cpp-dev:arm64=$yaml_version" "libyaml-cpp0.7:arm64=$yaml_version" 2>/dev/null); then
      rm -rf "$arm64_dir"
      mkdir -p "$arm64_dir"  # .deps itself may not exist yet (a fresh clone)
      unpacked=1
      for d in "$tmp_arm64"/*.deb; do dpkg-deb -x "$d" "$arm64_dir" || unpacked=0; done
      if [ "$unpacked" = 1 ]; then
        touch "$arm64_dir/.complete"
        say "yaml-cpp $yaml_version for arm64 in $arm64_dir"
      else
        say "could not unpack libyaml-cpp-dev:arm64 into $arm64_dir: the arm64 build and its test are skipped"
      fi
    else
      say "could not download libyaml-cpp-dev:arm64=$yaml_version: the arm64 build and its test are skipped"
    fi
    rm -rf "$tmp_arm64"
  fi
fi

# ---- MuJoCo from the official wheel ---------------------------------------
if [ ! -f "$mujoco_dir/.complete" ]; then
  case "$(uname -m)" in
    x86_64) platform=manylinux_2_28_x86_64 ;;
    aarch64) platform=manylinux_2_28_aarch64 ;;
    *) say "no MuJoCo wheel for $(uname -m); pass -DMUJOCO_ROOT=<dir> to CMake instead"; exit 1 ;;
  esac
  say "downloading the mujoco==$version wheel from PyPI"
  mkdir -p "$deps"
  tmp="$(mktemp -d "$deps/.tmp.XXXXXX")"
  trap 'rm -rf "$tmp"' EXIT
  # The C library inside does not depend on the Python version; fixing the tag
  # makes the download the same on every machine.
  python3 -m pip download --quiet --no-deps --only-binary=:all: \
    --python-version 3.11 --implementation cp --platform "$platform" \
    "mujoco==$version" -d "$tmp/wheel"
  wheel="$(ls "$tmp"/wheel/mujoco-*.whl)"
  python3 - "$wheel" "$tmp/unpacked" <<'PY'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    names = [n for n in z.namelist()
             if n.startswith(("mujoco/include/", "mujoco/plugin/")) or n.startswith("mujoco/libmujoco.so")]
    z.extractall(sys.argv[2], members=names)
PY
  rm -rf "$mujoco_dir"
  mv "$tmp/unpacked/mujoco" "$mujoco_dir"
  # The usual library layout, so that MUJOCO_ROOT can also point at a release tarball.
  mkdir -p "$mujoco_dir/lib"
  mv "$mujoco_dir"/libmujoco.so.* "$mujoco_dir/lib/"
  ln -sf "libmujoco.so.$version" "$mujoco_dir/lib/libmujoco.so"
  touch "$mujoco_dir/.complete"
  say "MuJoCo $version in $mujoco_dir"
fi

# ---- cantools (PyPI), which generates the CAN codec from the DBC -----------
cantools_version=45.1.0
cantools_dir="$deps/python"
if [ ! -f "$cantools_dir/.cantools-$cantools_version" ]; then
  say "installing cantools==$cantools_version from PyPI into $cantools_dir"
  rm -rf "$cantools_dir"
  python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore --target "$cantools_dir" "cantools==$cantools_version"
  touch "$cantools_dir/.cantools-$cantools_version"
fi

# ---- The official mujoco Python package, the pinned version, in a venv ------
# For python/crane_mujoco.py, scripts/view.sh and tests/python_test.sh: MuJoCo's own bindings and
# viewer with this project's plugins loaded (README, "MuJoCo's Python and viewer").
venv="$deps/venv"
if [ ! -f "$venv/.mujoco-$version" ]; then
  say "installing mujoco==$version (Python) into $venv"
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "mujoco==$version"
  touch "$venv/.mujoco-$version"
fi
