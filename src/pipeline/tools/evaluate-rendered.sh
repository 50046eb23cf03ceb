#!/bin/bash
# Issue 6's figures on rendered takes: every take of DATASET (folders with frames.csv) goes through
# `pointing-robot` itself (images -> tracker -> cascade -> recognizer), which writes the tracker's
# rows (--tracks) and its events; then `pointing-recognize --evaluate` scores those rows per
# direction estimator (frame level, all six in one run) and per gesture (one run per estimator).
# The rows are the ones the robot gave its recognizer, so the default estimator's gesture scores are
# the robot's own events.
#
#   src/pipeline/tools/evaluate-rendered.sh BUILD_DIR DATASET OUT_DIR [--seeds N,M,...]
#                                           [pointing-robot options...]
#
# e.g. build-sim/bin/pointing-sim --subjects 12 --seed 1 --render --no-markers --takes 1 --out /tmp/r320
#      src/pipeline/tools/evaluate-rendered.sh build-dir /tmp/r320 /tmp/r320-eval
# Writes OUT_DIR/<subject>/<take>/{tracks.csv,labels.csv,events.jsonl,robot.log},
# OUT_DIR/frames.json (per-estimator frame scores), OUT_DIR/gestures_<estimator>.json and prints a
# Markdown table on stdout. A `--models DIR` or `--config FILE` among the pointing-robot options
# is given to pointing-recognize too, so both score the same models and recognizer options (the
# per-estimator runs keep their own --estimator).
# --seeds 1,2,3,4: the tracker's particle filters are chaotic, so one seed says little about a
# change; the whole run is repeated per tracker seed (pointing-robot --seed) into
# OUT_DIR/seed_<N>/ and the table gives each figure's mean over the seeds with its range.
set -euo pipefail
usage() {
  echo "usage: $0 BUILD_DIR DATASET OUT_DIR [--seeds N,M,...] [pointing-robot options...]" >&2
  exit 2
}
[ $# -ge 3 ] || usage
build=$1 data=$2 out=$3
shift 3
estimators="head_hand shoulder_hand elbow_hand projection hmm hmm_posterior forearm_projection"
for a in "${@:2}"; do
  [ "$a" != "--seeds" ] || { echo "$0: --seeds must come once, right after OUT_DIR" >&2; exit 2; }
done
if [ "${1:-}" = "--seeds" ]; then
  [ $# -ge 2 ] && [[ $2 =~ ^[0-9]+(,[0-9]+)*$ ]] || {
    echo "$0: --seeds takes a comma-separated list of tracker seeds, e.g. 1,2,3,4" >&2
    exit 2
  }
  IFS=, read -r -a seeds <<< "$2"
  shift 2
  for a in "$@"; do
    case $a in
      --seed | --seed=*) echo "$0: --seeds and --seed exclude each other" >&2; exit 2 ;;
    esac
  done
  dirs=()
  for s in "${seeds[@]}"; do
    mkdir -p "$out/seed_$s"
    bash "$0" "$build" "$data" "$out/seed_$s" --seed "$s" "$@" > "$out/seed_$s/table.md"
    dirs+=("$out/seed_$s")
  done
  /usr/bin/python3 "$(dirname "$0")/rendered_table.py" "${dirs[@]}" -- $estimators
  exit 0
fi
recognize_options=()
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case ${args[i]} in
    --models | --config) [ $((i + 1)) -lt ${#args[@]} ] && recognize_options+=("${args[i]}" "${args[i + 1]}") ;;
    --models=* | --config=*) recognize_options+=("${args[i]}") ;;
  esac
done
robot=$build/bin/pointing-robot recognize=$build/bin/pointing-recognize
for exe in "$robot" "$recognize"; do
  [ -x "$exe" ] || { echo "$0: $exe not built" >&2; exit 2; }
done
[ -f "$data/scene.yml" ] || { echo "$0: $data/scene.yml missing" >&2; exit 2; }
mkdir -p "$out"
cp "$data/scene.yml" "$out/scene.yml"
takes=0
for take in "$data"/*/*/; do
  take=${take%/}
  [ -f "$take/frames.csv" ] && [ -f "$take/labels.csv" ] || continue
  rel=${take#"$data"/}
  mkdir -p "$out/$rel"
  cp "$take/labels.csv" "$out/$rel/labels.csv"
  [ -f "$take/meta.yml" ] && cp "$take/meta.yml" "$out/$rel/meta.yml"
  "$robot" --source "recording:$take" --scene "$data/scene.yml" --tracks "$out/$rel/tracks.csv" \
    --events "$out/$rel/events.jsonl" "$@" 2> "$out/$rel/robot.log"
  grep -h "frames in" "$out/$rel/robot.log" | sed "s|^.*\] |$rel: |" >&2
  takes=$((takes + 1))
done
[ $takes -gt 0 ] || { echo "$0: no rendered labelled take under $data" >&2; exit 2; }

"$recognize" --data "$out" "${recognize_options[@]}" --phases cascade --evaluate "$out/frames.json" --events /dev/null 2> /dev/null
for e in $estimators; do
  "$recognize" --data "$out" "${recognize_options[@]}" --phases cascade --estimator "$e" --evaluate "$out/gestures_$e.json" \
    --events /dev/null 2> /dev/null
done

/usr/bin/python3 "$(dirname "$0")/rendered_table.py" "$out" -- $estimators
