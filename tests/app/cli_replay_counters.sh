#!/usr/bin/env bash
# `ramp replay` of a real VLP-32C capture, DDS on loopback, and the counters
# of its final report: every packet decoded, scans assembled, maps made and
# handed to DDS telemetry, plans run, a clean stop. The cross build runs it
# with the arm64 binary under qemu (RAMP_BINARY is then a wrapper running it).
#   cli_replay_counters.sh RAMP_BINARY SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 src=$2 shared=$3
lidar=$shared/data/lidar
pcap=$lidar/nebula_vlp32_from_db3.pcap
[ -f "$pcap" ] || { echo "SKIP: $pcap absent (the shared captures are not checked out)"; exit 77; }
: "${CYCLONEDDS_URI:?DDS must stay on loopback: set CYCLONEDDS_URI}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A domain of its own (from the pid), so this can run beside the other DDS tests.
sed -e "s/  domain_id: 0/  domain_id: $((100 + $$ % 100))/" "$src/config/sim.yaml" > "$work/sim.yaml"
rc=0
"$ramp" replay --config "$work/sim.yaml" --pcap "$pcap" --sensor vlp32c \
  --calib "$lidar/ref/calib/cal_nebula_VLP32.yaml" --goal 20,0 --status-period-s 0 \
  > "$work/report.txt" 2> "$work/log.txt" || rc=$?
cat "$work/log.txt" "$work/report.txt"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[ "$rc" -eq 0 ] || fail "ramp replay exited $rc"
grep -q "stopped cleanly" "$work/log.txt" || fail "no clean stop"

# counter NAME: its value in the final report (fails when it is missing).
counter() {
  local value
  value=$(awk -v name="$1" '$1 == name {print $2}' "$work/report.txt")
  [ -n "$value" ] || fail "counter $1 missing from the report"
  echo "$value"
}
expect() {  # NAME OP VALUE (test(1) integer operators)
  local value
  value=$(counter "$1")
  [ "$value" "$2" "$3" ] || fail "$1 = $value, expected $2 $3"
}
packets=$(counter lidar.decoder.packets)
expect lidar.decoder.packets -gt 0
expect lidar.decoder.decoded -eq "$packets"
for rejected in wrong_size wrong_source bad_block_flag product_mismatch; do
  expect "lidar.decoder.$rejected" -eq 0
done
expect lidar.scans -gt 0
expect lidar.points -gt 0
expect mapper.updates -gt 0
expect mapper.published_telemetry -gt 0
expect control.plans -gt 0
expect control.plans_bad_input -eq 0
echo "PASS: replay of $(basename "$pcap"): $packets packets decoded, $(counter lidar.scans) scans," \
  "$(counter mapper.updates) map updates, $(counter control.plans) plans, clean stop"
