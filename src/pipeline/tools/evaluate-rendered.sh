#!/bin/bash
# Issue 6's figures on rendered takes: every take of DATASET (folders with frames.csv) goes through
# `pointing-robot` itself (images -> tracker -> cascade -> recognizer), which writes the tracker's
# rows (--tracks) and its events; then `pointing-recognize --evaluate` scores those rows per
# direction estimator (frame level, all six in one run) and per gesture (one run per estimator).
# The rows are the ones the robot fed its cascade, so the default estimator's gesture scores are the
# robot's own events.
#
#   src/pipeline/tools/evaluate-rendered.sh BUILD_DIR DATASET OUT_DIR [pointing-robot options...]
#
# e.g. build-sim/bin/pointing-sim --subjects 12 --seed 1 --render --no-markers --takes 1 --out /tmp/r320
#      src/pipeline/tools/evaluate-rendered.sh build-dir /tmp/r320 /tmp/r320-eval
# Writes OUT_DIR/<subject>/<take>/{tracks.csv,labels.csv,events.jsonl,robot.log},
# OUT_DIR/frames.json (per-estimator frame scores), OUT_DIR/gestures_<estimator>.json and prints a
# Markdown table on stdout. A `--models DIR` among the pointing-robot options is given to
# pointing-recognize too, so both score the same models.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_DIR DATASET OUT_DIR [pointing-robot options...]" >&2
  exit 2
fi
build=$1 data=$2 out=$3
shift 3
models=()
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case ${args[i]} in
    --models) [ $((i + 1)) -lt ${#args[@]} ] && models=(--models "${args[i + 1]}") ;;
    --models=*) models=(--models "${args[i]#--models=}") ;;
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

"$recognize" --data "$out" "${models[@]}" --phases cascade --evaluate "$out/frames.json" --events /dev/null 2> /dev/null
estimators="head_hand shoulder_hand elbow_hand projection hmm hmm_posterior"
for e in $estimators; do
  "$recognize" --data "$out" "${models[@]}" --phases cascade --estimator "$e" --evaluate "$out/gestures_$e.json" \
    --events /dev/null 2> /dev/null
done

/usr/bin/python3 - "$out" $estimators <<'EOF'
import json, sys
out, names = sys.argv[1], sys.argv[2:]
frames = json.load(open(f"{out}/frames.json"))
def f(x, fmt):
    return "-" if x is None else fmt.format(x)
print(f"{frames['takes']} takes, {frames['frames']} frames, phases from the {frames['provider']}\n")
print("| estimator | TSR (frames) | guidance error, m (mean / median, n) | cursor error, cm (mean, n) "
      "| direction error large / small, deg | selections right / wrong / spurious (gestures) "
      "| guidance <= 0.5 m (gestures) | cursor on the screen (gestures) |")
print("|---|---|---|---|---|---|---|---|")
for name in names:
    s = frames["estimators"][name]
    g = json.load(open(f"{out}/gestures_{name}.json"))["gestures"]
    ge, ce, de = s["guidance_error_m"], s["cursor_error_cm"], s["direction_error_deg"]
    print(f"| `{name}` | {f(s['target_selection_rate'], '{:.3f}')} ({s['target_frames']}) "
          f"| {f(ge['mean'], '{:.2f}')} / {f(ge['median'], '{:.2f}')}, {ge['n']} "
          f"| {f(ce['mean'], '{:.1f}')}, {ce['n']} "
          f"| {f(de.get('large', {}).get('mean'), '{:.1f}')} / {f(de.get('small', {}).get('mean'), '{:.1f}')} "
          f"| {f(g['selection_correct_rate'], '{:.2f}')} of {g['selection_gestures']} / {g['selection_wrong']} / {g['spurious_selections']} "
          f"| {f(g['guidance_ok_rate'], '{:.2f}')} of {g['guidance_gestures']} "
          f"| {f(g['cursor_ok_rate'], '{:.2f}')} of {g['cursor_gestures']} |")
EOF
