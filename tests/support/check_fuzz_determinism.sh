#!/usr/bin/env bash
# check_fuzz_determinism.sh RUN_FUZZER_ARGS...
# Runs tests/support/run_fuzzer.sh twice with the same arguments (its own
# work directory each time) and fails unless both runs end on the same
# coverage, features and corpus, and find the same new inputs: the suite's
# fuzz stage must give the same answer for the same commit.
set -euo pipefail
here=$(dirname "$0")
fuzzer=$1 work=$2
shift 2
for i in 1 2; do
  "$here/run_fuzzer.sh" "$fuzzer" "$work.$i" "$@" | tee "$work.$i.out" | grep 'result:'
  (cd "$work.$i/new" && find . -type f -exec sha1sum {} + | LC_ALL=C sort) >"$work.$i.new"
done
diff <(grep 'result:' "$work.1.out") <(grep 'result:' "$work.2.out") ||
  { echo "fuzz determinism: the two runs ended differently" >&2; exit 1; }
diff "$work.1.new" "$work.2.new" >/dev/null ||
  { echo "fuzz determinism: the two runs found different inputs" >&2; exit 1; }
echo "fuzz determinism: two runs identical ($(wc -l <"$work.1.new") new inputs each)"
