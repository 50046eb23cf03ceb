#!/usr/bin/env bash
# src/pipeline/tools/evaluate-rendered.sh on the shipped sample: one run writes the scores and a
# row per estimator (seven); --seeds repeats the run per tracker seed (each seed's run is the single run
# with --seed N) and its table gives the mean of the seeds; a --config reaches the scoring as well
# as the robot; bad --seeds are refused with exit 2.
#   evaluate_rendered_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
script=$src/src/pipeline/tools/evaluate-rendered.sh
sample=$src/data/sample
work=$(mktemp -d "${TMPDIR:-/tmp}/pointing_evaluate_rendered_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

bash "$script" "$build" "$sample" "$work/one" --seed 2 > "$work/one.md" 2> "$work/log" ||
  fail "script failed: $(cat "$work/log")"
[ -f "$work/one/frames.json" ] && [ -f "$work/one/s01/take01/events.jsonl" ] || fail "no scores written"
[ "$(grep -c '^| `' "$work/one.md")" -eq 7 ] || fail "not seven estimator rows: $(cat "$work/one.md")"
# The robot's own phase events are scored too (phase_events.py), with the take's 262 frames.
grep -q "^Phases (.* against labels.csv): right on 0\.[0-9]* of 262 frames; recall non_gesture" \
  "$work/one.md" || fail "no phase line: $(tail -n 1 "$work/one.md")"

bash "$script" "$build" "$sample" "$work/many" --seeds 1,2 > "$work/many.md" 2> "$work/log" ||
  fail "--seeds failed: $(cat "$work/log")"
cmp -s "$work/many/seed_2/table.md" "$work/one.md" || fail "seed 2's table differs from the single run's"
grep -q "mean \[range\] over 2 tracker seeds" "$work/many.md" || fail "no mean header: $(head -1 "$work/many.md")"
# The projection row's small-gesture direction error is the mean of the two seeds' (on the sample
# their TSRs are equal, these differ: 16.59 and 16.12 deg at this commit), with their range.
/usr/bin/python3 - "$work" <<'PY' || fail "mean wrong: $(grep projection "$work/many.md")"
import json, re, sys
w = sys.argv[1]
small = [json.load(open(f"{w}/many/seed_{s}/frames.json"))["estimators"]["projection"]
         ["direction_error_deg"]["small"]["mean"] for s in (1, 2)]
assert abs(small[0] - small[1]) > 0.15, f"the seeds no longer differ: {small}"
row = next(l for l in open(f"{w}/many.md") if l.startswith("| `projection`"))
cell = row.split("|")[5].split(" / ")[1]
m = re.match(r" *([0-9.]+) \[([0-9.]+)-([0-9.]+)\]", cell)
assert m, cell
for got, want in zip(map(float, m.groups()), (sum(small) / 2, min(small), max(small))):
    assert abs(got - want) <= 0.051, (cell, small)
PY

# A --config reaches the scoring too: the recognizer option below changes nothing in the tracker,
# so the rows are the single run's, but the scores of those rows are not.
printf 'task: {angular_tolerance_deg: 15}\n' > "$work/tolerance.yml"
bash "$script" "$build" "$sample" "$work/cfg" --seed 2 --config "$work/tolerance.yml" > "$work/cfg.md" \
  2> "$work/log" || fail "--config failed: $(cat "$work/log")"
cmp -s "$work/cfg/s01/take01/tracks.csv" "$work/one/s01/take01/tracks.csv" || fail "--config moved the rows"
cmp -s "$work/cfg/frames.json" "$work/one/frames.json" && fail "--config did not reach pointing-recognize"

# Bad input: one line, exit code 2.
for bad in "--seeds x" "--seeds 1,2 --seed 3" "--seeds" "--seed 3 --seeds 1,2"; do
  set +e
  # shellcheck disable=SC2086
  bash "$script" "$build" "$sample" "$work/bad" $bad > /dev/null 2> "$work/err"
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "exit code $rc for '$bad', expected 2"
  [ "$(wc -l < "$work/err")" -eq 1 ] || fail "not one line for '$bad': $(cat "$work/err")"
done
echo "ok"
