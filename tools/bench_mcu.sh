#!/usr/bin/env bash
# tools/bench_mcu.sh — instruction counts of the firmware on QEMU's mps2-an385,
# built for Cortex-M3 and for Cortex-M0, per frame and per covered pixel, for
# each mode (default scene, pose 0, 240x240 RGB565), split into the vertex
# stage, triangle setup and per-pixel work, against the goals:
#   gouraud <= 1.2 M instructions/frame on M3, phong <= 3.0 M on M3,
#   M0 within 1.5x of M3 (every mode).
# Then the RP2040 lines: the Pico firmware (preset pico, Cortex-M0+ at
# 125 MHz, strips sent by SPI1 + DMA while the next renders) in rp2040js
# (tools/pico/run.mjs), in emulated cycles, not silicon: render cycles per
# frame, frames per second of the overlapped loop, SPI busy time over the
# frame period, against the goals gouraud >= 50 fps, phong >= 25 fps and a
# frame period within 5 % of max(render, bus), with the pixel stage on the
# second core (qraster_pico) and on one core (qraster_pico_1core); then the
# partial updates (spans, rect: qraster_pico_spans/_rect, one core) against
# full frames on one core on a turntable step: cycles, fps, bus time and
# bytes sent per frame.
#
# Then the strips (issue 11) against the whole frame: 8-row strips on mps2
# with every vertex record and with 64, and the micro:bit's 16 KB build
# (preset microbit, QEMU's microbit machine: a Cortex-M0 at 16 MHz, SysTick
# = 62.5 instructions per tick) next to the same strips and cache built for
# mps2 (qraster_mps2_microbit).
#
# Usage: bash tools/bench_mcu.sh     (configures and builds the host, mps2-m3,
#        mps2-m0 and microbit presets where needed; prints the tables on stdout)
#
# Counting: QEMU runs with -icount shift=0, one instruction per virtual ns;
# SysTick on the 25 MHz system clock then ticks every 40 instructions (the
# firmware measures this ratio on a loop of known length and the script checks
# it). Frame totals come from the firmware built without profiling marks
# (qraster_mps2_noprof.elf); the split comes from the profiled build
# (qraster_mps2.elf), whose marks add the overhead shown in the last column.
# QEMU's Cortex-M3 executes the M0 build unchanged (ARMv6-M is a subset of
# ARMv7-M): the M0 figures count the instructions of the ARMv6-M code, not
# Cortex-M0 cycles.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

log() { printf 'bench_mcu: %s\n' "$*" >&2; }
die() { log "ERROR: $*"; exit 1; }
command -v qemu-system-arm >/dev/null || die "qemu-system-arm not found (bash tools/setup.sh)"

if [ ! -x build/host/tools/scene_to_c ] || [ ! -x build/host/host/qraster ]; then
  log "building the host preset (scene_to_c, qraster)"
  cmake --preset host >/dev/null
  cmake --build --preset host --target scene_to_c qraster >/dev/null
fi
for preset in mps2-m3 mps2-m0 microbit pico; do
  [ -f "build/$preset/CMakeCache.txt" ] || { log "configuring $preset"; cmake --preset "$preset" >/dev/null; }
  log "building $preset"
  cmake --build --preset "$preset" >/dev/null
done

work="$(mktemp -d --tmpdir qraster-bench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
run() {  # run PRESET ELF-NAME [MACHINE INSTRUCTIONS-PER-TICK] -> report path
  local dir="$work/$1-$2" machine="${3:-mps2-an385}" ipt="${4:-40.000}"
  mkdir -p "$dir"
  (cd "$dir" && timeout 120 qemu-system-arm -M "$machine" -nographic -monitor none \
     -semihosting-config enable=on,target=native -icount shift=0 \
     -kernel "$root/build/$1/firmware/boards/$2.elf") >"$dir/qemu.log" 2>&1 ||
    die "$1 $2: QEMU/firmware failed (status $?): $(tail -n 3 "$dir/qemu.log")"
  grep -q "instructions_per_tick=$ipt" "$dir/report.txt" ||
    die "$1 $2: calibration is not $ipt instructions per tick: $(grep calibration "$dir/report.txt")"
  echo "$dir/report.txt"
}
for preset in mps2-m3 mps2-m0; do
  for elf in qraster_mps2 qraster_mps2_noprof qraster_mps2_strips qraster_mps2_tiny qraster_mps2_microbit; do
    log "running $preset $elf under QEMU"
    run "$preset" "$elf" >/dev/null
  done
done
log "running microbit qraster_microbit under QEMU"
run microbit qraster_microbit microbit 62.500 >/dev/null

# key=value fields of the pose-0 frame line of a mode.
field() {  # field REPORT MODE KEY
  awk -v mode="$2" -v key="$3" '$1 == "frame" && $0 ~ (" mode=" mode " ") && $0 ~ / pose=0 / {
      for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == key) { print kv[2]; exit } } }' "$1"
}

# One row per target and mode: cpu mode instr(noprof) instr(profiled) covered vertex setup pixel other.
rows="$work/rows"
for preset in mps2-m3 mps2-m0; do
  cpu="${preset#mps2-}"
  prof="$work/$preset-qraster_mps2/report.txt" plain="$work/$preset-qraster_mps2_noprof/report.txt"
  for mode in diffuse gouraud phong; do
    echo "${cpu^^} $mode $(field "$plain" "$mode" instructions) $(field "$prof" "$mode" instructions)" \
         "$(field "$plain" "$mode" covered) $(field "$prof" "$mode" vertex) $(field "$prof" "$mode" setup)" \
         "$(field "$prof" "$mode" pixel) $(field "$prof" "$mode" other)"
  done
done >"$rows"

awk -v rotate="$(field "$work/mps2-m3-qraster_mps2/report.txt" phong rotate)" '
function M(x) { return sprintf("%.3f M", x / 1e6) }
{ cpu[NR] = $1; mode[NR] = $2; n[NR] = $3; p[NR] = $4; px[NR] = $5; v[NR] = $6; s[NR] = $7; x[NR] = $8; o[NR] = $9
  if ($1 == "M3") m3[$2] = $3 }
END {
  printf "qraster firmware on QEMU mps2-an385: 240x240 RGB565, default scene (assets/bunny.gltf), pose 0 (rotate %s)\n", rotate
  printf "instructions, counted with QEMU -icount shift=0 (SysTick at 25 MHz = 40 instructions per tick, calibrated)\n\n"
  printf "per frame         %12s | %11s %11s %11s %9s | %6s | %s\n", "total", "vertex", "setup", "pixel", "other", "marks", "goal"
  line = sprintf("%110s", ""); gsub(/ /, "-", line); print line
  for (i = 1; i <= NR; ++i) {
    if (cpu[i] == "M3" && mode[i] == "gouraud") { r = n[i] / 1.2e6; goal = sprintf("<= 1.2 M on M3: %.2fx the goal, %s", r, r <= 1 ? "met" : "NOT met") }
    else if (cpu[i] == "M3" && mode[i] == "phong") { r = n[i] / 3.0e6; goal = sprintf("<= 3.0 M on M3: %.2fx the goal, %s", r, r <= 1 ? "met" : "NOT met") }
    else if (cpu[i] == "M0") { r = n[i] / m3[mode[i]]; goal = sprintf("M0 <= 1.5x M3: %.2fx M3, %s", r, r <= 1.5 ? "met" : "NOT met") }
    else goal = "(no goal)"
    if (goal ~ /NOT met/) missed++
    printf "%-3s %-13s %12s | %11s %11s %11s %9s | %5.1f%% | %s\n", cpu[i], mode[i], M(n[i]), M(v[i]), M(s[i]), M(x[i]), M(o[i]),
           100 * (p[i] - n[i]) / n[i], goal
  }
  printf "\nper covered pixel %12s | %11s %11s %11s | %s\n", "total", "vertex", "setup", "pixel", "covered pixels"
  print line
  for (i = 1; i <= NR; ++i)
    printf "%-3s %-13s %12.0f | %11.0f %11.0f %11.0f | %d\n", cpu[i], mode[i], n[i] / px[i], v[i] / px[i], s[i] / px[i], x[i] / px[i], px[i]
  printf "\ntotal: the build without profiling marks; vertex/setup/pixel/other: the profiled build, by the core'"'"'s\n"
  printf "QR_PROFILE stages (other = what runs outside them: per-frame uniforms, cache reset, part of the cluster loop);\nmarks: what the marks add to the frame.\n"
  printf "%s\n", missed ? missed " goal(s) not met." : "All goals met."
}' "$rows"

# The strip variants (issue 11) against the whole frame of the same mode.
strip_rows="$(sed -n 's/.* strip_rows=\([0-9]*\).*/\1/p' "$work/mps2-m3-qraster_mps2_strips/report.txt" | head -1)"
printf '\nstrips of %s rows (begin_frame, then render_rows per strip; its clear not counted, as in the whole frame), goal <= 1.3x the whole frame\n' "$strip_rows"
printf '%-20s %14s %22s %26s\n' "" "whole frame" "strips, all records" "strips, 64-record cache"
for preset in mps2-m3 mps2-m0; do
  cpu="${preset#mps2-}"
  for mode in diffuse gouraud phong; do
    whole=$(field "$work/$preset-qraster_mps2_noprof/report.txt" "$mode" instructions)
    strips=$(field "$work/$preset-qraster_mps2_strips/report.txt" "$mode" instructions)
    tiny=$(field "$work/$preset-qraster_mps2_tiny/report.txt" "$mode" instructions)
    awk -v c="${cpu^^}" -v m="$mode" -v w="$whole" -v s="$strips" -v t="$tiny" 'BEGIN {
      printf "%-3s %-16s %12.3f M %12.3f M %5.2fx %s %12.3f M %5.2fx %s\n", c, m, w / 1e6, s / 1e6, s / w,
             s / w <= 1.3 ? "met" : "NOT", t / 1e6, t / w, t / w <= 1.3 ? "met" : "NOT" }'
  done
done

# The micro:bit (16 KB of RAM) against the whole frame; it cannot hold one, so
# its whole frame is the mps2 M0 build's (the same ARMv6-M code).
mb="$work/microbit-qraster_microbit/report.txt"
mb_rows="$(sed -n 's/.* strip_rows=\([0-9]*\).*/\1/p' "$mb" | head -1)"
mb_slots="$(sed -n 's/.* cache_slots=\([0-9]*\).*/\1/p' "$mb" | head -1)"
printf '\nmicro:bit: strips of %s rows, a %s-record cache (%s), goal <= 1.3x the whole frame\n' "$mb_rows" "$mb_slots" \
  "$(sed -n 's/^ram \(.*\) failures=.*/\1/p' "$mb")"
printf '%-20s %14s %27s %26s\n' "" "whole frame" "same strips, built for mps2" "micro:bit (QEMU microbit)"
for preset in mps2-m3 mps2-m0; do
  cpu="${preset#mps2-}"
  for mode in diffuse gouraud phong; do
    whole=$(field "$work/$preset-qraster_mps2_noprof/report.txt" "$mode" instructions)
    same=$(field "$work/$preset-qraster_mps2_microbit/report.txt" "$mode" instructions)
    micro=$([ "$cpu" = m0 ] && field "$mb" "$mode" instructions || echo 0)
    awk -v c="${cpu^^}" -v m="$mode" -v w="$whole" -v s="$same" -v u="$micro" 'BEGIN {
      line = sprintf("%-3s %-16s %12.3f M %12.3f M %5.2fx %s", c, m, w / 1e6, s / 1e6, s / w, s / w <= 1.3 ? "met" : "NOT")
      if (u > 0) line = line sprintf(" %12.3f M %5.2fx %s", u / 1e6, u / w, u / w <= 1.3 ? "met" : "NOT")
      print line }'
  done
done

# The Pico in rp2040js: the steady-state pose-0 frame of each mode (the
# second pose-0 frame, which follows a frame still on the wire), full frames;
# then per mode the three update modes (qraster_pico_1core, _spans, _rect) on the
# turntable step (pose 4, 3 degrees on from pose 3, which is on the wire).
[ -f tools/pico/node_modules/rp2040js/package.json ] || die "rp2040js is not installed in tools/pico (bash tools/setup.sh)"
for u in "" _1core _spans _rect; do
  log "running pico qraster_pico$u in rp2040js"
  node tools/pico/run.mjs "build/pico/firmware/boards/qraster_pico$u.elf" --report "$work/pico$u.txt" >/dev/null ||
    die "pico qraster_pico$u: the harness failed"
done
strip_rows="$(sed -n 's/.* strip_rows=\([0-9]*\).*/\1/p' "$work/pico.txt" | head -1)"
printf '\nRP2040 (Pico, Cortex-M0+ at 125 MHz, rp2040js emulated cycles, not silicon): 240x240 ST7789 over SPI1 at 62.5 MHz,\n'
printf 'strips of %s rows sent by DMA while the next renders; pose 0, steady state (full-frame updates), the pixel\n' "${strip_rows:-?}"
printf 'stage on core 1 (qraster_pico: core 0 sets the triangles up, core 1 draws them), then all on one core\n'
printf '(qraster_pico_1core); render cycles are core 0'"'"'s GP26 time, core 1 busy the cycles core 1 executed in the frame\n'
for u in "" _1core; do
  awk -v cores="$([ -z "$u" ] && echo 2 || echo 1)" '$1 == "frame" && / pose=0 / {
    for (i = 3; i <= NF; ++i) { split($i, kv, "="); f[kv[1]] = kv[2] }
    if (seen[f["mode"]]++ != 1) next
    mode = f["mode"]; r = f["render_cycles"]; p = f["period_cycles"]; b = f["bus_cycles"]
    fps = 125e6 / p; util = 100 * b / p; over = 100 * (p / (r > b ? r : b) - 1)
    goal = mode == "gouraud" ? 50 : mode == "phong" ? 25 : 0
    c1 = cores == 2 ? sprintf("  core 1 busy %d (%.0f %%)", f["core1_busy_cycles"], 100 * f["core1_busy_cycles"] / p) : ""
    printf "RP2040  %-8s %10d cycles/frame  %6.2f fps  %5.1f %% bus   %d core%s%s   period %d cycles, %.2f %% over max(render, bus) %s%s\n",
           mode, r, fps, util, cores, cores == 2 ? "s" : "", c1, p, over, over <= 5 ? "(<= 5 %: met)" : "(> 5 %: NOT met)",
           goal ? sprintf("; goal >= %d fps: %s", goal, fps >= goal ? "met" : "NOT met") : ""
  }' "$work/pico$u.txt"
done
printf '\nRP2040 updates, turntable step (pose 4 after pose 3: 3 degrees about y), per mode: full frames, then only what\n'
printf 'changed (the previous frame kept in RAM, %s B; per strip, the rules of qraster/display/partial.h), all on one\n' \
  "$(sed -n 's/.* prev_frame_bytes=\([0-9]*\).*/\1/p' "$work/pico_spans.txt" | head -1)"
printf 'core (the previous frame leaves no room for core 1'"'"'s ring and stack)\n'
for mode in diffuse gouraud phong; do
  for u in _1core _spans _rect; do
    awk -v want="$mode" '$1 == "frame" && / pose=4 / {
      for (i = 3; i <= NF; ++i) { split($i, kv, "="); f[kv[1]] = kv[2] }
      if (f["mode"] != want) next
      r = f["render_cycles"]; p = f["period_cycles"]; b = f["bus_cycles"]
      printf "RP2040  %-8s %-5s %10d cycles/frame  %6.2f fps  %5.1f %% bus   %6d bytes sent (%d of %d pixels changed, %d sent, %d windows)\n",
             want, f["update"], r, 125e6 / p, 100 * b / p, f["sent_bytes"], f["changed_pixels"], 240 * 240, f["sent_pixels"], f["windows"]
    }' "$work/pico$u.txt"
  done
done
