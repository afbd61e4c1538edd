# Sourced by the CAN end-to-end scripts: a work directory, a bench config
# (sim.yaml with the seqpacket CAN transport in it, wheels off the ground, no
# DDS) and the clean-up of the processes they start.
#   source can_bench_env.sh SOURCE_DIR SHARED_DIR [extra sed -e expressions...]
src=$1 shared=$2
shift 2
pcap=$shared/data/lidar/nebula_vlp16_from_db3.pcap
[ -f "$pcap" ] || { echo "SKIP: $pcap absent (../shared/data)"; exit 77; }
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
sed -e "s|transport: socketcan|transport: seqpacket|" \
    -e "s|socket_path: /tmp/ramp-can.sock|socket_path: $work/can.sock|" \
    -e "s|on_bench: false|on_bench: true|" \
    -e '/^dds:/,/^$/ s/enabled: true/enabled: false/' \
    "$@" "$src/config/sim.yaml" > "$work/bench.yaml"
