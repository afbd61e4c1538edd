#!/usr/bin/env bash
# scripts/results: its table holds against docs/results (every name's command
# and place exist, every name the docs give is in it) and a broken place is
# refused naming the result; one quick result (bench_rt's same-thread ring
# benchmark, briefly) is written headed with its command, machine, date and
# commit into a temporary results directory, replacing only its own block
# where the file has one and adding a section where it has none.
#   results_script.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src=$1
export RAMP_BUILD_DIR=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
results() {
  "$src/scripts/results" "$@"
}

# The table against the committed docs, then against a copy with rt's block cut.
results --check || fail "scripts/results --check on docs/results"
mkdir -p "$work/broken"
cp "$src"/docs/results/*.md "$work/broken/"
for d in "$src"/docs/results/*/; do
  mkdir -p "$work/broken/$(basename "$d")"
  cp "$d/README.md" "$work/broken/$(basename "$d")/" 2> /dev/null
done
sed -i '/^<!-- end scripts\/results rt -->$/d' "$work/broken/benchmarks.md"
RESULTS_DIR=$work/broken results --check > /dev/null 2> "$work/broken.err" &&
  fail "--check passed with rt's block cut"
grep -q "^rt: .*has no block '<!-- scripts/results rt -->'" "$work/broken.err" ||
  fail "--check did not name rt: $(cat "$work/broken.err")"

# One run of the rt result, in a file with a stale block and one without.
export BENCH_ARGS="--benchmark_filter=BM_RingPushPopSameThread --benchmark_min_time=0.01"
mkdir -p "$work/with" "$work/without"
printf 'above\n<!-- scripts/results rt -->\nstale\n<!-- end scripts/results rt -->\nbelow\n' \
  > "$work/with/benchmarks.md"
for dir in with without; do
  RESULTS_DIR=$work/$dir results rt > "$work/$dir.out" 2>&1 || fail "scripts/results rt: $(cat "$work/$dir.out")"
done
commit=$(git -C "$src" rev-parse --short HEAD 2> /dev/null || echo unknown)
for dir in with without; do
  md=$work/$dir/benchmarks.md
  for want in "- command: \`BENCH_ARGS='$BENCH_ARGS' scripts/bench rt\`" \
    "- machine: $(uname -srm), " ", $(nproc) cores, " "- date: $(date -u +%Y-%m-%d) " \
    "- commit: $commit" "BM_RingPushPopSameThread" "<!-- end scripts/results rt -->"; do
    grep -qF -e "$want" "$md" || fail "$dir: no '$want' in $(cat "$md")"
  done
  [ "$(grep -cxF '<!-- scripts/results rt -->' "$md")" -eq 1 ] || fail "$dir: not one rt block"
done
if [ "$(head -n 1 "$work/with/benchmarks.md")" != above ] ||
  [ "$(tail -n 1 "$work/with/benchmarks.md")" != below ] || grep -q stale "$work/with/benchmarks.md"; then
  fail "the block was not replaced in place"
fi
grep -qx "## rt" "$work/without/benchmarks.md" || fail "no section added where there was no block"

[ "$failures" -eq 0 ] || exit 1
echo "scripts/results: table checked, rt written with its header"
