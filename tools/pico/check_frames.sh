#!/usr/bin/env bash
# tools/pico/check_frames.sh — run the Pico firmware in rp2040js (run.mjs) and
# check that every frame the panel received is byte-identical to the host
# simulator's frame of its mode and pose.
#
#   check_frames.sh --elf FW.elf --host-qraster QRASTER --panel-decode PANEL_DECODE
#                   --scene SCENE.gltf --poses "X,Y,Z;..." --work DIR
#                   [--node node] [--max-cycles N]
#
# The harness writes DIR/capture.qrcap (qraster-panel's capture format), the
# firmware's UART output DIR/uart.txt and DIR/report.txt (a line per frame:
# "frame N mode=M pose=K rotate=X,Y,Z ... render_cycles= period_cycles= ...").
# Frame N is rebuilt by `panel_decode DIR/capture.qrcap --frame N --raw` and
# compared with `qraster render SCENE --mode M --rotate X,Y,Z --raw`. With
# partial updates (qraster_pico_spans/_rect) the panel's memory keeps what
# earlier frames wrote, and panel_decode accumulates every window into it, so
# frame N is the panel after frame N's windows. Exit 0 only if the harness
# succeeded, every frame matched and there are as many as the firmware's
# header line says (frames=N).
set -euo pipefail

node=node elf="" host="" decode="" scene="" poses="" work="" max_cycles=2000000000
die() { printf 'check_frames: %s\n' "$*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    --elf) elf="$2" ;;
    --host-qraster) host="$2" ;;
    --panel-decode) decode="$2" ;;
    --scene) scene="$2" ;;
    --poses) poses="$2" ;;
    --work) work="$2" ;;
    --node) node="$2" ;;
    --max-cycles) max_cycles="$2" ;;
    *) die "unknown argument '$1'" ;;
  esac
  shift 2 || die "missing value for '$1'"
done
for v in elf host decode scene poses work; do [ -n "${!v}" ] || die "--$v is required"; done
[ -f "$elf" ] || die "$elf: no such file"
[ -x "$host" ] || die "$host: not executable (build the host preset first)"
[ -x "$decode" ] || die "$decode: not executable (build the host preset first)"
command -v "$node" >/dev/null || die "$node: not found (tools/setup.sh installs nodejs)"
here="$(cd "$(dirname "$0")" && pwd)"
[ -f "$here/node_modules/rp2040js/package.json" ] || die "rp2040js is not installed in $here: run tools/setup.sh (npm ci there)"

rm -rf "$work"
mkdir -p "$work/panel" "$work/host"
"$node" "$here/run.mjs" "$elf" --capture "$work/capture.qrcap" --uart "$work/uart.txt" --report "$work/report.txt" \
  --max-cycles "$max_cycles" || die "the harness failed on $(basename "$elf") (see above)"

IFS=';' read -r -a pose_list <<<"$poses"
failed=0 compared=0
while read -r _ n rest; do
  mode="$(sed -n 's/.*\bmode=\([a-z]*\).*/\1/p' <<<"$rest")"
  pose="$(sed -n 's/.*\bpose=\([0-9]*\).*/\1/p' <<<"$rest")"
  [ -n "$mode" ] && [ -n "$pose" ] || { printf 'frame %s: no mode/pose in the report line\n' "$n"; failed=$((failed + 1)); continue; }
  rotate="${pose_list[$pose]}"
  "$decode" "$work/capture.qrcap" --frame "$n" --raw "$work/panel/frame$n.raw" >/dev/null ||
    { printf 'frame %s: panel_decode failed\n' "$n"; failed=$((failed + 1)); continue; }
  ref="$work/host/${mode}_pose$pose.raw"
  [ -f "$ref" ] || "$host" render "$scene" --mode "$mode" --rotate "$rotate" --size 240x240 --raw "$ref" \
    --out "$work/host/${mode}_pose$pose.png" >/dev/null
  if cmp -s "$work/panel/frame$n.raw" "$ref"; then
    printf 'same     frame %s: %s pose %s (rotate %s)\n' "$n" "$mode" "$pose" "$rotate"
  else
    bytes="$( (cmp -l "$work/panel/frame$n.raw" "$ref" 2>/dev/null || true) | wc -l)"
    printf 'DIFFERS  frame %s: %s pose %s (rotate %s): %s bytes differ\n' "$n" "$mode" "$pose" "$rotate" "$bytes"
    failed=$((failed + 1))
  fi
  compared=$((compared + 1))
done < <(grep '^frame ' "$work/report.txt")
expected="$(sed -n 's/^qraster-pico .* frames=\([0-9]*\) .*/\1/p' "$work/report.txt" | head -1)"
[ -n "$expected" ] || { printf 'no frames=N in the firmware header line of %s\n' "$work/report.txt"; expected=-1; failed=$((failed + 1)); }
[ "$compared" -eq "$expected" ] || { printf '%s frames in the report, the firmware sent %s\n' "$compared" "$expected"; failed=$((failed + 1)); }
# The whole capture must decode without protocol errors too.
"$decode" "$work/capture.qrcap" --png "$work/panel/last.png" || { printf 'panel_decode found protocol errors\n'; failed=$((failed + 1)); }
[ "$failed" -eq 0 ] || die "$failed problem(s); $compared frames compared (files in $work)"
# Which cores drew them (the firmware's cores=, the harness's core 1 line if it ran).
grep -o 'cores=[0-9]*\( core1_stack_used=[0-9]* of [0-9]*\)\?' "$work/report.txt" | head -1 || true
grep '^core1 ' "$work/report.txt" || true
printf 'check_frames: all %d frames the panel received byte-identical to the host simulator (%s)\n' "$compared" "$(basename "$elf")"
