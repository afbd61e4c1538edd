#!/usr/bin/env bash
# run_fuzzer.sh FUZZER WORK RUNS MAX_LEN CORPUS_DIR REGRESSION_DIR [SEED...]
# The fuzz test of the suite: the same answer for the same commit.
#  1. replays every checked-in corpus input, every regression input (each
#     input that ever crashed) and the SEEDS that exist (shared captures);
#  2. runs RUNS mutations from a fixed seed (-seed=1), starting from the
#     corpus, the regressions and the seeds in a fixed order (-seed_inputs,
#     sorted by name: directory order differs between file systems, and
#     libFuzzer's order decides which mutations it tries).
# Fails on any crash, leak, sanitizer report or timeout (libFuzzer exits
# non-zero). New bugs are hunted with random seeds by scripts/fuzz, not here.
set -euo pipefail
fuzzer=$1 work=$2 runs=$3 max_len=$4 corpus=$5 regressions=$6
shift 6
name=$(basename "$fuzzer")
rm -rf "$work"
mkdir -p "$work/new"

# Inputs only: notes and READMEs live beside the directories, not in them.
list_inputs() { [ -d "$1" ] && find "$1" -maxdepth 1 -type f | LC_ALL=C sort || true; }
list_inputs "$corpus" >"$work/inputs.txt"
list_inputs "$regressions" >>"$work/inputs.txt"
echo "$name: replaying $(wc -l <"$work/inputs.txt") checked-in inputs"
[ -s "$work/inputs.txt" ] || { echo "$name: no corpus in $corpus" >&2; exit 1; }

common=(-timeout=120 -rss_limit_mb=2048 -artifact_prefix="$work/")
# Replay: the files given one by one are each run once.
mapfile -t inputs <"$work/inputs.txt"
"$fuzzer" "${common[@]}" "${inputs[@]}" >"$work/replay.log" 2>&1 ||
  { tail -50 "$work/replay.log"; echo "$name: a checked-in input fails" >&2; exit 1; }

# The shared captures are read in place (never copied into the repository):
# replayed whole, and their first max_len bytes seed the mutations too.
cp "$work/inputs.txt" "$work/mutation_seeds.txt"
for seed in "$@"; do
  if [ -e "$seed" ]; then
    mapfile -t files < <(if [ -d "$seed" ]; then find "$seed" -maxdepth 1 -type f | LC_ALL=C sort;
                         else echo "$seed"; fi)
    echo "$name: replaying ${#files[@]} input(s) from $seed"
    "$fuzzer" "${common[@]}" "${files[@]}" >"$work/seeds.log" 2>&1 ||
      { tail -50 "$work/seeds.log"; echo "$name: shared seed $seed fails" >&2; exit 1; }
    printf '%s\n' "${files[@]}" >>"$work/mutation_seeds.txt"
  else
    echo "$name: seed $seed absent (no ../shared checkout), replaying without it"
  fi
done

# libFuzzer reads -seed_inputs=@FILE as one comma-separated list.
paste -sd, "$work/mutation_seeds.txt" >"$work/mutation_seeds.csv"
# Address-space randomisation changes the order of pointer-keyed containers
# (yaml-cpp keeps its nodes in one), hence the coverage libFuzzer sees: run
# without it where the kernel lets us.
norandom=()
if setarch "$(uname -m)" -R true 2>/dev/null; then norandom=(setarch "$(uname -m)" -R); fi
echo "$name: $runs mutations from seed 1 (max_len $max_len)"
# No RSS-watching thread (its allocations shift the heap addresses the main
# thread gets) and no timed corpus reload: a per-allocation memory limit
# instead, and nothing that depends on the clock.
"${norandom[@]}" "$fuzzer" "${common[@]}" -rss_limit_mb=0 -malloc_limit_mb=2048 -reload=0 \
  -seed=1 -runs="$runs" -max_len="$max_len" -print_final_stats=1 \
  -seed_inputs=@"$work/mutation_seeds.csv" "$work/new" >"$work/mutate.log" 2>&1 ||
  { tail -60 "$work/mutate.log"; echo "$name: the fixed-seed run failed" >&2; exit 1; }
# The run in one line (coverage, features, corpus) for the log.
done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$work/mutate.log" | tail -1 |
  sed -E 's/[[:space:]]+/ /g; s/ (exec\/s|rss): [0-9]+[^ ]*//g' || true)
echo "$name: result: $done_line; new inputs $(find "$work/new" -type f | wc -l)"
