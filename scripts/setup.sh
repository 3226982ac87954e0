#!/usr/bin/env bash
# Installs what the project needs and is quick when everything is present:
#  - Debian packages (only the missing ones), the arm64 cross build's among them:
#    all mandatory, setup stops (exit 1) naming any it cannot install;
#  - the pinned MuJoCo wheel from PyPI, unpacked into .deps/mujoco-<version>;
#  - Debian's kernel and its CAN modules, unpacked into .deps/vm, for the
#    SocketCAN test in a virtual machine (tests/vcan_vm_test.sh).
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
  ccache  # a clean clone's build reuses what another checkout compiled (CMakeLists.txt, CRANE_CCACHE)
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libosmesa6-dev ffmpeg gnuplot-nox libyaml-cpp-dev slurm-wlm libreaderwriterqueue-dev
  clang libclang-rt-14-dev  # clang and its libFuzzer runtime, for the fuzz targets (fuzz/)
  xvfb x11-apps  # a virtual display and xwd, for the MuJoCo viewer's test (tests/python_test.sh)
  qemu-system-x86 busybox-static iproute2  # the virtual machine with a kernel CAN stack (tests/vcan_vm_test.sh)
  util-linux mount  # unshare, mount: the installed programs run with the source tree hidden (tests/package_test.sh)
)
# Every package is mandatory: each is a tool or library some test uses, and a
# machine where one is missing must not give a green run (issue 19, part 7).
# When apt cannot install them, setup stops here naming them (exit 1).
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
sudo_cmd=() can_install=1
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo_cmd=(sudo); else can_install=0; fi
fi
# apt-get install of the given packages, or stop naming them and why.
install_or_stop() {
  local what="$1" status=0
  shift
  [ "$can_install" = 1 ] || { say "cannot install $what, not root and no sudo: $*"; exit 1; }
  say "installing $what: $*"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq || status=$?
  if [ "$status" -eq 0 ]; then "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "$@" >/dev/null || status=$?; fi
  if [ "$status" -ne 0 ]; then
    say "could not install $what (apt-get exit $status): $*; the tests need every one of them"; exit 1
  fi
}
missing=()
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then install_or_stop "Debian packages" "${missing[@]}"; fi

# ---- The arm64 target (scripts/build_arm64.sh, tests/arm64_test.sh) -----------
# The cross compiler, qemu to try its programs here (and `file`, which the test
# asks), and the target's libraries crane-deploy links, from Debian multiarch;
# with them come libc6:arm64 and libstdc++6:arm64, which qemu runs it with.
# yaml-cpp's development package is not Multi-Arch: same (installing it for
# arm64 removes the host's), so it is unpacked into .deps/aarch64-linux-gnu
# instead.
arm64_packages=(g++-aarch64-linux-gnu qemu-user-static file libfmt-dev:arm64 libyaml-cpp0.7:arm64)
arm64_dir="$deps/aarch64-linux-gnu"
arm64_missing=()
for p in "${arm64_packages[@]}"; do installed "$p" || arm64_missing+=("$p"); done
if [ ${#arm64_missing[@]} -gt 0 ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    [ "$can_install" = 1 ] && "${sudo_cmd[@]}" dpkg --add-architecture arm64 ||
      { say "could not add the arm64 architecture (dpkg --add-architecture arm64), needed for ${arm64_missing[*]}"; exit 1; }
  fi
  install_or_stop "the arm64 cross build's packages" "${arm64_missing[@]}"
fi
if [ ! -f "$arm64_dir/.complete" ]; then
  yaml_version="$(dpkg-query -W -f='${Version}' libyaml-cpp0.7:arm64)"
  tmp_arm64="$(mktemp -d)"
  if ! (cd "$tmp_arm64" && apt-get download -qq "libyaml-cpp-dev:arm64=$yaml_version" "libyaml-cpp0.7:arm64=$yaml_version"); then
    rm -rf "$tmp_arm64"
    say "could not download libyaml-cpp-dev:arm64=$yaml_version (apt-get download), needed by the arm64 build"; exit 1
  fi
  rm -rf "$arm64_dir"
  mkdir -p "$arm64_dir"  # .deps itself may not exist yet (a fresh clone)
  for d in "$tmp_arm64"/*.deb; do
    dpkg-deb -x "$d" "$arm64_dir" || { rm -rf "$tmp_arm64"; say "could not unpack $d into $arm64_dir"; exit 1; }
  done
  rm -rf "$tmp_arm64"
  touch "$arm64_dir/.complete"
  say "yaml-cpp $yaml_version for arm64 in $arm64_dir"
fi

# ---- Every program a test runs, on the PATH ---------------------------------
# A package can be installed and its program still not found (a PATH without
# /usr/sbin, a broken install): said here, naming the package, not later as a
# confusing test failure.
tools=(cmake:cmake ccache:ccache g++:build-essential python3:python3 ffmpeg:ffmpeg gnuplot:gnuplot-nox
       clang:clang clang++:clang slurmctld:slurm-wlm slurmd:slurm-wlm sbatch:slurm-wlm squeue:slurm-wlm
       sinfo:slurm-wlm Xvfb:xvfb xwd:x11-apps aarch64-linux-gnu-g++:g++-aarch64-linux-gnu
       qemu-aarch64-static:qemu-user-static file:file qemu-system-x86_64:qemu-system-x86
       busybox:busybox-static /usr/sbin/ip:iproute2 /usr/sbin/tc:iproute2)
absent=()
for t in "${tools[@]}"; do command -v "${t%%:*}" >/dev/null || absent+=("${t%%:*} (package ${t#*:})"); done
if [ ${#absent[@]} -gt 0 ]; then
  say "not on the PATH after setup: ${absent[*]}; the tests need every one of them"; exit 1
fi

# ---- A kernel with CAN, for the virtual machine (tests/vcan_vm_test.sh) -----
# This machine's kernel has no AF_CAN. Debian's stock kernel has vcan and
# can-raw as modules: the package linux-image-amd64 depends on is downloaded
# (apt-get download, not installed into this system) and only the kernel and
# the five modules the guest loads are unpacked from it, into .deps/vm.
vm_dir="$deps/vm"
vm_modules=(net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko
            net/sched/sch_plug.ko)
if [ ! -f "$vm_dir/.complete" ]; then
  kernel_package() { apt-cache depends linux-image-amd64 2> /dev/null | sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -1; }
  kpkg="$(kernel_package)"
  if [ -z "$kpkg" ] && [ "$can_install" = 1 ]; then "${sudo_cmd[@]}" apt-get update -qq && kpkg="$(kernel_package)"; fi
  [ -n "$kpkg" ] || { say "no kernel package: apt-cache depends linux-image-amd64 names none (for tests/vcan_vm_test.sh)"; exit 1; }
  kver="${kpkg#linux-image-}"
  tmp_vm="$(mktemp -d)"
  if ! (cd "$tmp_vm" && apt-get download -qq "$kpkg" 2> >(grep -v 'unsandboxed' >&2)); then
    rm -rf "$tmp_vm"; say "could not download $kpkg (apt-get download), needed by tests/vcan_vm_test.sh"; exit 1
  fi
  members=("./boot/vmlinuz-$kver")
  for m in "${vm_modules[@]}"; do members+=("./lib/modules/$kver/kernel/$m"); done
  if ! dpkg-deb --fsys-tarfile "$tmp_vm"/*.deb | tar -x -C "$tmp_vm" "${members[@]}"; then
    rm -rf "$tmp_vm"; say "could not unpack ${members[*]} from $kpkg"; exit 1
  fi
  rm -rf "$vm_dir"
  mkdir -p "$vm_dir/modules"
  mv "$tmp_vm/boot/vmlinuz-$kver" "$vm_dir/vmlinuz"
  for m in "${vm_modules[@]}"; do mv "$tmp_vm/lib/modules/$kver/kernel/$m" "$vm_dir/modules/"; done
  echo "$kver" > "$vm_dir/kernel-version"
  rm -rf "$tmp_vm"
  touch "$vm_dir/.complete"
  say "kernel $kver and its CAN modules in $vm_dir"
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
# For scripts/view.sh, which installs the package crane_mujoco into it (pip install .): MuJoCo's own bindings
# and viewer with this project's plugins (docs/python.md). The tests make a fresh venv of their own.
venv="$deps/venv"
if [ ! -f "$venv/.mujoco-$version" ]; then
  say "installing mujoco==$version (Python) into $venv"
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "mujoco==$version"
  touch "$venv/.mujoco-$version"
fi
