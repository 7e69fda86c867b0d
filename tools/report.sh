#!/usr/bin/env bash
# Regenerates docs/report.md and docs/report_{diffuse,gouraud,phong}.png: the
# speed-against-error sweep (every configuration in tools/report/report.py's
# POINTS built in build/sweep/<name> with QR_EXTRA_DEFINES and measured with
# qraster_sweep_point; its firmware built for Cortex-M3 and M0 in
# build/sweep-mcu/<cpu>/<name> and counted under QEMU: the speed axis of the
# Pareto front), Google Benchmark of the default build, and tools/bench_mcu.sh.
# From scratch on 2 cores: 27.8 min at 77c964d; 99 min at f5a734b, on a machine busy with other work.
# Usage: bash tools/report.sh [--rounds N] [--procs N] [--only a,b] [--no-mcu] ...   (--help)
# Needs cmake, a C++17 compiler, libbenchmark-dev, gnuplot-nox, python3, arm-none-eabi-gcc and
# qemu-system-arm (all installed by tools/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 tools/report/report.py "$@"
