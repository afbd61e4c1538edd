#!/usr/bin/env bash
# run_fuzzer.sh FUZZER WORKDIR SECONDS [SEED_DIR_OR_FILE...]
# A bounded libFuzzer run: seeds the working corpus from the given files or
# directories (the real captures), then fuzzes for SECONDS. Fails on any crash
# or sanitizer report (libFuzzer exits non-zero).
set -euo pipefail
fuzzer=$1 work=$2 seconds=$3
shift 3
mkdir -p "$work"
for seed in "$@"; do
  if [ -d "$seed" ]; then
    find "$seed" -maxdepth 1 -type f -size -2M -exec cp -n {} "$work"/ \; 2>/dev/null || true
  elif [ -f "$seed" ]; then
    cp -n "$seed" "$work"/ 2>/dev/null || true
  else
    echo "run_fuzzer: seed $seed absent, fuzzing without it"
  fi
done
exec "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/../" "$work"
