#!/usr/bin/env bash
# The project's test command: installs what it needs, builds every preset and
# runs every test (host, sanitizers, firmware under QEMU, panel cross builds).
# Usage: bash tools/test.sh            (from anywhere; as root on Debian bookworm)
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup.sh

step() { printf '\n== %s\n' "$*"; }

# Host: simulator, tools, unit and accuracy tests.
step "host build"
cmake --preset host
cmake --build --preset host
step "host tests"
ctest --preset host

# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
step "sanitize build"
cmake --preset sanitize
cmake --build --preset sanitize
step "sanitize tests"
ctest --preset sanitize

# Cross builds; each preset is listed in CMakePresets.json.
for preset in $(bash tools/cross_presets.sh); do
  step "$preset build"
  cmake --preset "$preset"
  cmake --build --preset "$preset"
  if cmake --list-presets=test 2>/dev/null | grep -q "\"$preset\""; then
    step "$preset tests"
    ctest --preset "$preset"
  fi
done
# libFuzzer targets under ASan + UBSan (clang), about a minute each.
step "fuzz"
bash tools/fuzz.sh 60

step "all tests passed"
