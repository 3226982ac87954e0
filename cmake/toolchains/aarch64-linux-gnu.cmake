# Cross-compiling for 64-bit ARM Linux with Debian's g++-aarch64-linux-gnu.
# The target's libraries come from Debian multiarch (libfmt-dev:arm64,
# libyaml-cpp0.7:arm64 in /usr/lib/aarch64-linux-gnu; scripts/setup.sh
# installs them); the header-only ones (Eigen, CLI11, nlohmann-json,
# readerwriterqueue) are the host's, Architecture: all. Programs run at build
# time (Python with cantools) are the host's.
# Usage: cmake -S . -B build-arm64 -DCRANE_RUNTIME_ONLY=ON \
#          -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Multiarch: find_package and find_library look in lib/aarch64-linux-gnu, not
# in the host's lib/x86_64-linux-gnu.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# yaml-cpp's development package for arm64, unpacked by scripts/setup.sh (it
# cannot be installed beside the host's: it is not Multi-Arch: same).
list(APPEND CMAKE_PREFIX_PATH "${CMAKE_CURRENT_LIST_DIR}/../../.deps/aarch64-linux-gnu/usr")
