#!/usr/bin/env bash
# Rebuilds the shipped models/ from the simulator's 12-subject corpus (seed 1, 10 frames/s,
# track-level takes at 320x240 noise). Usage: bash training/rebuild_models.sh [BUILD_DIR]
# (default build/). Needs the targets pointing-sim and pointing-train built in BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
corpus="$(mktemp -d)"
trap 'rm -rf "$corpus"' EXIT
"$build/bin/pointing-sim" --subjects 12 --seed 1 --fps 10 --out "$corpus/corpus" > /dev/null
"$build/bin/pointing-train" --data "$corpus/corpus" --out models
