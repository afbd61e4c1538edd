#!/usr/bin/env bash
# The command line of every subcommand (CLI11): --help exits 0 on stdout and
# lists every flag; an unknown flag, a missing value and a bad value exit 2
# with a message on stderr that names the flag and says what it wants. Every
# case fails while parsing: no stack is started, no file is read.
#   cli_usage.sh RAMP_BINARY
set -uo pipefail
ramp=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# expect RC PATTERN ARGS...: `ramp ARGS` exits RC and its output matches PATTERN
# (an extended regex; stdout for rc 0, stderr otherwise).
expect() {
  local want=$1 pattern=$2
  shift 2
  "$ramp" "$@" > "$work/out" 2> "$work/err"
  local rc=$? stream="$work/err"
  [ "$want" -eq 0 ] && stream="$work/out"
  if [ "$rc" -ne "$want" ] || ! grep -Eq -e "$pattern" "$stream"; then
    echo "FAIL: ramp $* -> exit $rc (want $want), output does not match '$pattern':"
    cat "$work/out" "$work/err"
    failures=$((failures + 1))
  fi
}

# help_lists CMD FLAG...: `ramp CMD --help` exits 0 and names each FLAG.
help_lists() {
  local cmd=$1
  shift
  for flag in "$@"; do expect 0 "(^|[ ,])$flag([ ,={]|$)" "$cmd" --help; done
  expect 0 "Usage: ramp $cmd" "$cmd" -h
}

run_flags=(--config --rt --duration-s --status-period-s --goal --static-pose)
help_lists run "${run_flags[@]}" --no-can
help_lists replay "${run_flags[@]}" --pcap --sensor --calib --metadata --rate --can --no-can
help_lists check-config FILE --markdown
help_lists decode --pcap --sensor --calib --metadata --cut-deg --min-range --max-range --port \
  --no-product-check --out
help_lists map --cloud --labels --pose --method --config --out
help_lists plan --map --start --goal --out --png --config --pipeline --reading --alpha --speed \
  --iterations --samples --threads --seed
help_lists top --config --period-s --once --timeout-s

# Unknown flags, one per command (with its required options: a missing one is
# reported first).
plan=(plan --map m --start 0,0,0 --goal 1,1 --out o.csv)
expect 2 "ramp run: .*not expected: --bogus" run --config c --bogus
expect 2 "ramp replay: .*not expected: --bogus" replay --config c --pcap p --bogus
expect 2 "ramp check-config: .*not expected: --bogus" check-config c --bogus
expect 2 "ramp decode: .*not expected: --bogus" decode --pcap p --sensor vlp16 --out o --bogus
expect 2 "ramp map: .*not expected: --bogus" map --cloud c --out o --bogus
expect 2 "ramp plan: .*not expected: --bogus" "${plan[@]}" --bogus
expect 2 "ramp top: .*not expected: --bogus" top --bogus

# Missing values.
expect 2 "ramp run: --config: .*missing" run --config
expect 2 "ramp plan: --seed: .*missing" "${plan[@]}" --seed
expect 2 "ramp top: --period-s: .*missing" top --period-s
expect 2 "ramp plan: --map is required" plan --start 0,0,0 --goal 1,1 --out o.csv
expect 2 "ramp decode: --sensor is required" decode --pcap p --out o
expect 2 "ramp check-config: FILE is required" check-config
expect 2 "ramp check-config: .*excludes" check-config --markdown a.yaml
expect 0 '^\| `planner\.samples` \| integer \| `[0-9]+` \| \[16, 65536\]' check-config --markdown

# Bad values: the flag, what it wants and what it found.
expect 2 "ramp plan: --alpha: wants a number >= 0, found '-1'" "${plan[@]}" --alpha -1
expect 2 "ramp plan: --iterations: wants a whole number in 1..100000, found '1.5'" \
  "${plan[@]}" --iterations 1.5
expect 2 "ramp plan: --samples: wants a whole number in 16..65536, found '8'" "${plan[@]}" --samples 8
expect 2 "ramp plan: --pipeline: wants one of p1, p2, p3, ramp, found 'p9'" "${plan[@]}" --pipeline p9
expect 2 "ramp plan: --start: wants X,Y,YAW \(3 comma-separated numbers\), found '0,0'" \
  plan --map m --start 0,0 --goal 1,1 --out o.csv
expect 2 "ramp plan: --goal: wants X,Y .*found '1,x'" plan --map m --start 0,0,0 --goal 1,x --out o.csv
expect 2 "ramp run: --duration-s: wants a number >= 0, found 'abc'" run --config c --duration-s abc
expect 2 "ramp run: --rt: wants one of off, best-effort, strict, found 'hard'" run --config c --rt hard
expect 2 "ramp run: --static-pose: wants X,Y,YAW" run --config c --static-pose 1,2,3,4
expect 2 "ramp replay: --rate: wants a number >= 0, found 'fast'" replay --config c --pcap p --rate fast
expect 2 "ramp replay: --sensor: wants one of vlp16, vlp32c, hdl32e, ouster" \
  replay --config c --pcap p --sensor hdl64
expect 2 "ramp decode: --port: wants a whole number in 0..65535, found '70000'" \
  decode --pcap p --sensor vlp16 --out o --port 70000
expect 2 "ramp map: --pose: wants x,y,z,roll,pitch,yaw" map --cloud c --out o --pose 1,2,3
expect 2 "ramp map: --method: wants one of inflation, raytrace" map --cloud c --out o --method grid
expect 2 "ramp top: --period-s: wants a number > 0, found '0'" top --period-s 0
expect 2 "not expected: extra" check-config a.yaml extra
# Negative numbers are values, not flags.
expect 2 "ramp plan: --alpha: wants a number >= 0, found '-5'" \
  plan --map m --start -1,-2,-0.5 --goal -3,4 --out o.csv --alpha -5

# The dispatcher: no command and an unknown command are usage errors too.
expect 2 "usage: ramp COMMAND"
expect 2 "unknown command 'bogus'" bogus
expect 0 "ramp COMMAND --help" --help

if [ "$failures" -ne 0 ]; then
  echo "$failures case(s) failed"
  exit 1
fi
echo "PASS: every subcommand's --help and usage errors"
