#!/usr/bin/env bash
# Soak test (issue 9): pointing-robot on FRAMES synthetic frames -- the shipped simulated take
# data/sample/s01/take01 (262 frames) replayed in a loop through the recording source's
# ?loop=N option, as fast as it goes -- sampling its resident memory and progress every
# INTERVAL seconds. Passes when, after the warm-up (the first 10 % of the frames, at least
# 2,000), resident memory grows by at most 1 MB (1024 kB) and the frame rate per CPU second
# (immune to other load on a shared machine) of the last quarter of the run is within 10 % of
# the first quarter's. Prints one JSON line with the figures; exit 1 when a check fails.
#
#   scripts/soak.sh [FRAMES=100000] [BUILD_DIR=build-sim] [INTERVAL=5]
#
# Not in CI: 100,000 frames took 21 min on the shared 2-core machine (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-100000}
build=${2:-build-sim}
interval=${3:-5}
robot=$build/bin/pointing-robot
take=data/sample/s01/take01
[ -x "$robot" ] || { echo "soak: $robot not built (ninja -C $build pointing-robot)" >&2; exit 2; }
take_frames=$(($(wc -l < "$take/frames.csv") - 1))
loops=$(( (frames + take_frames - 1) / take_frames ))
work=$(mktemp -d /tmp/pointing-soak.XXXXXX)
samples=$work/samples.csv
echo "wall_s,frames,rss_kb,cpu_s" > "$samples"
"$robot" --source "recording:$take?realtime=0&loop=$loops" --frames "$frames" \
  --events "$work/events.jsonl" --trace "$work/trace.csv" 2> "$work/robot.log" &
pid=$!
ticks=$(getconf CLK_TCK)
start=$(date +%s.%N)
while kill -0 "$pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2> /dev/null || true)
  cpu=$(awk -v t="$ticks" '{print ($14 + $15) / t}' "/proc/$pid/stat" 2> /dev/null || true)
  done_frames=0
  [ -f "$work/trace.csv" ] && done_frames=$(($(wc -l < "$work/trace.csv") - 1))
  now=$(date +%s.%N)
  [ -n "$rss" ] && [ -n "$cpu" ] && \
    echo "$(echo "$now - $start" | bc),$done_frames,$rss,$cpu" >> "$samples"
  sleep "$interval"
done
wait "$pid" || { echo "soak: pointing-robot failed, see $work/robot.log" >&2; tail -n 5 "$work/robot.log" >&2; exit 1; }
/usr/bin/python3 - "$samples" "$frames" "$work" <<'PY'
import csv, json, sys
path, frames, work = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rows = [dict((k, float(v)) for k, v in r.items()) for r in csv.DictReader(open(path))]
warm = max(2000, frames // 10)
after = [r for r in rows if r["frames"] >= warm]
if len(after) < 8:
    print(json.dumps({"error": "too few samples after the warm-up", "samples": len(rows)}))
    sys.exit(1)
base = after[0]
growth_kb = max(r["rss_kb"] for r in after) - base["rss_kb"]
q = len(after) // 4
def rate(a, b, key):  # frames per unit of `key` between two samples
    return (b["frames"] - a["frames"]) / max(1e-9, b[key] - a[key])
first_cpu, last_cpu = rate(after[0], after[q], "cpu_s"), rate(after[-1 - q], after[-1], "cpu_s")
first_wall, last_wall = rate(after[0], after[q], "wall_s"), rate(after[-1 - q], after[-1], "wall_s")
drift = (last_cpu - first_cpu) / first_cpu
out = {
    "frames": frames, "samples": len(rows), "warmup_frames": warm,
    "rss_after_warmup_kb": base["rss_kb"], "rss_max_kb": max(r["rss_kb"] for r in after),
    "rss_last_kb": after[-1]["rss_kb"], "rss_growth_kb": growth_kb,
    "fps_cpu_first_quarter": round(first_cpu, 2), "fps_cpu_last_quarter": round(last_cpu, 2),
    "fps_wall_first_quarter": round(first_wall, 2), "fps_wall_last_quarter": round(last_wall, 2),
    "fps_cpu_drift": round(drift, 4), "wall_s": round(rows[-1]["wall_s"], 1), "work": work,
    "pass": growth_kb <= 1024 and abs(drift) <= 0.10,
}
print(json.dumps(out))
sys.exit(0 if out["pass"] else 1)
PY
