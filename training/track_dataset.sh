#!/usr/bin/env bash
# Writes a training dataset whose tracks.csv are the tracker's own rows: every take of DATASET
# that has images (frames.csv) goes through `pointing-track` (the rows `pointing-robot --tracks`
# writes, the ones the cascade sees online); labels.csv, meta.yml and tracks_gt.csv are copied.
# This is the paper's protocol for stage 1 (section 6.1: the tracker's positions are recorded
# with the marker states) and what a user does with recorded people.
#
#   bash training/track_dataset.sh [--config FILE] BUILD_DIR DATASET OUT_DIR [SUBJECT_PREFIX]
#
# --config FILE passes a YAML file's `tracker:` section to every `pointing-track` run (the
# section `pointing-robot --config` reads; `pointing-robot --print-config` lists it).
# SUBJECT_PREFIX renames the subjects sNN -> <prefix>NN (folders and meta.yml), so that datasets
# rendered with different simulator seeds can be merged into one OUT_DIR. docs/models.md
# "Stage 1 on the tracker's rows" has the recipe and the figures.
set -euo pipefail
usage="usage: $0 [--config FILE] BUILD_DIR DATASET OUT_DIR [SUBJECT_PREFIX]"
config_args=()
if [ "${1:-}" = --config ]; then
  [ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
  [ -f "$2" ] || { echo "$0: --config $2: no such file" >&2; exit 2; }
  config_args=(--config "$2")
  shift 2
fi
if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "$usage" >&2
  exit 2
fi
build=$1 data=$2 out=$3 prefix=${4:-}
track=$build/bin/pointing-track
[ -x "$track" ] || { echo "$0: $track not built" >&2; exit 2; }
[ -f "$data/scene.yml" ] || { echo "$0: $data/scene.yml missing" >&2; exit 2; }
mkdir -p "$out"
cp "$data/scene.yml" "$out/scene.yml"
takes=0
for take in "$data"/*/*/; do
  take=${take%/}
  [ -f "$take/frames.csv" ] && [ -f "$take/labels.csv" ] || continue
  subject=$(basename "$(dirname "$take")") name=$(basename "$take")
  [ -n "$prefix" ] && subject=$prefix${subject#s}
  dest=$out/$subject/$name
  mkdir -p "$dest"
  cp "$take/labels.csv" "$dest/labels.csv"
  [ -f "$take/tracks_gt.csv" ] && cp "$take/tracks_gt.csv" "$dest/tracks_gt.csv"
  if [ -f "$take/meta.yml" ]; then
    if [ -n "$prefix" ]; then
      sed "s/^subject: .*/subject: $subject/" "$take/meta.yml" > "$dest/meta.yml"
    else
      cp "$take/meta.yml" "$dest/meta.yml"
    fi
  fi
  "$track" --source "recording:$take" --out "$dest" "${config_args[@]}" 2> "$dest/track.log" ||
    { echo "$0: pointing-track failed on $take: $(tail -n 1 "$dest/track.log")" >&2; exit 2; }
  echo "$subject/$name: $(($(wc -l < "$dest/tracks.csv") - 1)) rows" >&2
  takes=$((takes + 1))
done
[ $takes -gt 0 ] || { echo "$0: no take with images and labels under $data" >&2; exit 2; }
