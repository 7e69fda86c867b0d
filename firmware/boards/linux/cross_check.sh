#!/usr/bin/env bash
# cross_check.sh ARCH SOURCE_DIR HOST_QRASTER_PANEL SCENE_DATA
#
# The CTest panel_cross_<arch> of the host build: configures and builds the
# linux-<arch> preset (QR_PANEL_ONLY cross build), runs its unit tests under
# qemu-user, then runs the cross-built qraster-panel under qemu with the
# capture transport and checks that its captures are byte-identical to the
# host build's for the same options.
set -euo pipefail
arch="$1" src="$2" host_panel="$3" scene="$4"
case "$arch" in
  armhf) triplet=arm-linux-gnueabihf qemu=qemu-arm ;;
  arm64) triplet=aarch64-linux-gnu qemu=qemu-aarch64 ;;
  *) echo "cross_check: unknown arch '$arch' (armhf, arm64)" >&2; exit 2 ;;
esac
for tool in "$triplet-g++" "$qemu"; do
  command -v "$tool" >/dev/null || { echo "cross_check: $tool not found — run tools/setup.sh" >&2; exit 1; }
done
[ -f "$scene" ] || { echo "cross_check: $scene missing — build the host tree first" >&2; exit 1; }

build="$src/build/linux-$arch"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
step() {  # step NAME COMMAND...: quiet unless it fails
  if ! "${@:2}" >"$work/log" 2>&1; then
    tail -n 40 "$work/log" >&2
    echo "cross_check: $arch: $1 failed (full log above)" >&2
    exit 1
  fi
}
cd "$src"
step "configure (cmake --preset linux-$arch)" cmake --preset "linux-$arch" -DQR_PANEL_SCENE_DATA="$scene"
step "build (cmake --build --preset linux-$arch)" cmake --build --preset "linux-$arch"
step "unit tests under $qemu (ctest --preset linux-$arch)" ctest --preset "linux-$arch"
echo "cross_check: $arch: built $build, unit tests pass under $qemu"

target_panel="$build/firmware/boards/linux/qraster-panel"
machine="$(readelf -h "$target_panel" | sed -n 's/^ *Machine: *//p')"
case "$arch:$machine" in
  armhf:ARM|arm64:AArch64) ;;
  *) echo "cross_check: $target_panel is a '$machine' program, not $arch" >&2; exit 1 ;;
esac
n=0
while read -r opts; do
  n=$((n + 1))
  # shellcheck disable=SC2086
  "$host_panel" --capture "$work/host$n.cap" $opts
  # shellcheck disable=SC2086
  "$qemu" -L "/usr/$triplet" "$target_panel" --capture "$work/target$n.cap" $opts
  if ! cmp "$work/host$n.cap" "$work/target$n.cap"; then
    echo "cross_check: $arch: capture differs from the host build's for: $opts" >&2
    exit 1
  fi
  echo "cross_check: $arch: identical capture ($(stat -c %s "$work/host$n.cap") bytes) for: $opts"
done <<'OPTS'
--frames 6 --panel st7789-240x240 --partial spans
--frames 4 --panel ili9341-320x240 --rotation 270 --mirror --partial rect --mode gouraud --step 11
--frames 3 --panel st7789-240x320 --rotation 90 --partial off --mode diffuse
OPTS
