#!/usr/bin/env bash
# Regenerates docs/report.md and docs/report_{diffuse,gouraud,phong}.png: the
# speed-against-error sweep (every configuration in tools/report/report.py's
# POINTS built in build/sweep/<name> with QR_EXTRA_DEFINES, measured with
# qraster_sweep_point), Google Benchmark of the default build, and
# tools/bench_mcu.sh's output when that script exists.
# Usage: bash tools/report.sh [--rounds N] [--reps N] [--only a,b] [--no-mcu] ...   (--help)
# Needs cmake, a C++17 compiler, libbenchmark-dev, gnuplot-nox, python3 (tools/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 tools/report/report.py "$@"
