#!/usr/bin/env bash
# training/track_dataset.sh on the shipped sample: the rows it writes are pointing-track's own,
# the labels, truth and scene come along, a prefix renames the subject (folder and meta.yml),
# --config reaches pointing-track, and a folder without scene.yml, a bad config or a missing one
# is refused with exit code 2.
#   track_dataset_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
script=$src/training/track_dataset.sh
sample=$src/data/sample
work=$(mktemp -d "${TMPDIR:-/tmp}/pointing_track_dataset_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

bash "$script" "$build" "$sample" "$work/out" x 2> "$work/log" || fail "script failed: $(cat "$work/log")"
take=$work/out/x01/take01
[ -f "$work/out/scene.yml" ] && cmp -s "$work/out/scene.yml" "$sample/scene.yml" || fail "scene.yml not copied"
cmp -s "$take/labels.csv" "$sample/s01/take01/labels.csv" || fail "labels.csv not copied"
cmp -s "$take/tracks_gt.csv" "$sample/s01/take01/tracks_gt.csv" || fail "tracks_gt.csv not copied"
grep -qx "subject: x01" "$take/meta.yml" || fail "meta.yml subject not renamed: $(grep subject "$take/meta.yml")"
# The rows are pointing-track's, not the recording's own tracks.csv.
mkdir "$work/direct"
"$build/bin/pointing-track" --source "recording:$sample/s01/take01" --out "$work/direct" 2> /dev/null
cmp -s "$take/tracks.csv" "$work/direct/tracks.csv" || fail "rows differ from pointing-track's"
cmp -s "$take/tracks.csv" "$sample/s01/take01/tracks.csv" && fail "rows are the recording's own tracks.csv"
grep -q "x01/take01: 262 rows" "$work/log" || fail "no per-take line: $(cat "$work/log")"

# Without a prefix the subject keeps its name.
bash "$script" "$build" "$sample" "$work/plain" 2> /dev/null
cmp -s "$work/plain/s01/take01/meta.yml" "$sample/s01/take01/meta.yml" || fail "meta.yml changed without a prefix"

# --config reaches pointing-track: the config's seed gives pointing-track's rows at that seed,
# which differ from the default seed's.
printf 'tracker:\n  seed: 7\n' > "$work/seed7.yml"
bash "$script" --config "$work/seed7.yml" "$build" "$sample" "$work/cfg" 2> /dev/null ||
  fail "script failed with --config"
mkdir "$work/direct7"
"$build/bin/pointing-track" --source "recording:$sample/s01/take01" --out "$work/direct7" --seed 7 2> /dev/null
cmp -s "$work/cfg/s01/take01/tracks.csv" "$work/direct7/tracks.csv" || fail "--config rows differ from pointing-track --seed 7"
cmp -s "$work/cfg/s01/take01/tracks.csv" "$work/direct/tracks.csv" && fail "--config had no effect on the rows"

# Bad input: one line, exit code 2.
# refused WHAT PATTERN ARGS...: the script run with ARGS exits 2 and its stderr matches PATTERN.
refused() {
  local what=$1 pattern=$2 rc
  shift 2
  set +e
  bash "$script" "$@" 2> "$work/err"
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "exit code $rc for $what, expected 2"
  grep -q "$pattern" "$work/err" || fail "$what message: $(cat "$work/err")"
}
printf 'tracker:\n  skin:\n    min_lumaa: 20\n' > "$work/bad.yml"
refused "a bad config" "tracker.skin.min_lumaa" --config "$work/bad.yml" "$build" "$sample" "$work/badcfg"
refused "a missing config" "missing.yml" --config "$work/missing.yml" "$build" "$sample" "$work/nocfg"
mkdir "$work/empty"
refused "a folder without scene.yml" "scene.yml missing" "$build" "$work/empty" "$work/none"
echo "ok"
