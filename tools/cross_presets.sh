#!/usr/bin/env bash
# Prints the cross-build configure presets of CMakePresets.json (every preset
# but host and sanitize), in file order.
cd "$(dirname "$0")/.."
python3 -c '
import json
for p in json.load(open("CMakePresets.json"))["configurePresets"]:
    if p["name"] not in ("host", "sanitize") and not p.get("hidden"):
        print(p["name"])
'
