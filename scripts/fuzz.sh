#!/usr/bin/env bash
# Runs every libFuzzer target in build-fuzz/fuzz for SECONDS each (default 30) on a copy of its seed
# corpus (fuzz/corpus/<name>). A crash leaves its input in build-fuzz/crashes/ and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
mkdir -p build-fuzz/crashes
status=0
for bin in build-fuzz/fuzz/fuzz_*; do
  name=$(basename "$bin"); name=${name#fuzz_}
  work=build-fuzz/corpus-work/$name
  mkdir -p "$work"
  if "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
      -artifact_prefix=build-fuzz/crashes/"$name"- "$work" "fuzz/corpus/$name" \
      > "build-fuzz/$name.log" 2>&1; then
    echo "fuzz: $name ok ($(grep -o 'Done [0-9]* runs' "build-fuzz/$name.log"))" >&2
  else
    echo "fuzz: $name FAILED, see build-fuzz/$name.log and build-fuzz/crashes/" >&2
    tail -n 30 "build-fuzz/$name.log" >&2
    status=1
  fi
done
exit $status
