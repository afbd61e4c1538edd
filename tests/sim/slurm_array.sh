#!/usr/bin/env bash
# A small experiment as a Slurm job array on a one-node Slurm cluster started
# here: munged, slurmctld and slurmd (Debian's munge and slurm-wlm) run from a
# temporary directory on free ports with every file of theirs in it, and are
# stopped at the end whatever happened. docs/cluster/experiment.sbatch is
# submitted as an array of 2 over a short hill30 trial of two pipelines,
# the merge as a job depending on it (the commands docs/cluster documents);
# the merged trials must hold every pipeline and seed exactly once, and the
# parts' manifests the shards Slurm gave them. Skips (77) with a message where
# the daemons are absent or cannot start.
#   slurm_array.sh RAMP_SIM_BINARY SOURCE_DIR
set -euo pipefail
ramp_sim=$1
src=$2
export PATH=$PATH:/usr/sbin:/sbin

skip() {
  echo "SKIP: $*"
  exit 77
}
fail() {
  echo "FAIL: $*"
  exit 1
}

for tool in munged munge slurmctld slurmd sbatch scontrol sinfo python3; do
  command -v "$tool" > /dev/null || skip "$tool absent (scripts/setup installs munge and slurm-wlm)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/ramp-slurm.XXXXXX")
chmod 755 "$work"  # munged wants its socket's directory searchable by all
export SLURM_CONF=$work/slurm.conf

# Logs of the daemons and jobs, shown when the test fails or skips.
show_logs() {
  local f
  for f in "$work"/*.log; do
    if [ -f "$f" ]; then
      echo "--- $f"
      tail -n 20 "$f"
    fi
  done
}

# Stops what this test started, by the ids in its own pid files.
stop_cluster() {
  local rc=$? f pid
  set +e  # stop everything, whatever fails on the way
  [ "$rc" -eq 0 ] || show_logs
  for f in slurmd slurmctld munged; do
    pid=$(cat "$work/$f.pid" 2> /dev/null) || continue
    kill "$pid" 2> /dev/null || continue
    for _ in $(seq 50); do
      kill -0 "$pid" 2> /dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2> /dev/null || true
  done
  rm -rf "$work"
  exit "$rc"
}
trap stop_cluster EXIT

start_munge() {
  head -c 1024 /dev/urandom > "$work/munge.key"
  chmod 400 "$work/munge.key"
  munged --socket="$work/munge.sock" --key-file="$work/munge.key" --log-file="$work/munged.log" \
    --pid-file="$work/munged.pid" --seed-file="$work/munged.seed" ||
    skip "munged does not start"
  munge -S "$work/munge.sock" -n | unmunge -S "$work/munge.sock" > /dev/null ||
    skip "munge credentials do not round-trip"
}

# Two TCP ports free now, for slurmctld and slurmd.
free_ports() {
  python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])'
}

# One node (this host, 2 CPUs, each array task on one), no accounting, no
# cgroups; a job whose dependency can never be met is cancelled, not kept.
write_slurm_conf() {
  local node=$1 ports
  read -r -a ports <<< "$(free_ports)"
  mkdir -p "$work/state" "$work/spool"
  cat > "$SLURM_CONF" << EOF
ClusterName=ramptest
SlurmctldHost=$node(127.0.0.1)
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge.sock
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=kill_invalid_depend
SlurmdParameters=config_overrides
ReturnToService=2
MailProg=/bin/true
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=2048 State=UNKNOWN
PartitionName=ramp Nodes=$node Default=YES MaxTime=10 State=UP
EOF
}

start_slurm() {
  local node
  node=$(hostname -s)
  write_slurm_conf "$node"
  slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start"
  slurmd -f "$SLURM_CONF" -N "$node" || skip "slurmd does not start"
  for _ in $(seq 100); do
    [ "$(sinfo -h -N -o %T 2> /dev/null)" = idle ] && return 0
    sleep 0.2
  done
  skip "the node did not come up idle in 20 s: $(sinfo -h -N -o '%T %E' 2>&1)"
}

# The experiment, chosen through the sbatch script's environment: hill30 cut
# to 2 simulated seconds a trial, p1 and ramp60 on seed 5: one trial a task.
submit_experiment() {
  sed 's/time_limit_s: 60.0/time_limit_s: 2.0/' "$src/config/scenarios/hill30.yaml" > "$work/short.yaml"
  export RAMP_SIM=$ramp_sim SOURCE_ARGS="--scenario $work/short.yaml" PIPELINES=p1,ramp60 \
    PARTS=$work/parts TRIALS=1 SEED=5
  local opts=(--cpus-per-task=1 --mem=256M --time=5)
  local array
  array=$(cd "$src" && sbatch --parsable --array=0-1 "${opts[@]}" --output="$work/task-%a.log" \
    docs/cluster/experiment.sbatch)
  local merge
  merge=$(sbatch --parsable --dependency="afterok:$array" "${opts[@]}" --output="$work/merge.log" \
    --wrap "$ramp_sim merge --no-figures --out $work/merged $work/parts/part*")
  local state
  state=$(wait_for_job "$merge" 120)
  [ "$state" = COMPLETED ] || fail "the merge job $merge after the array job $array: $state"
}

# Polls a job (faster than sbatch --wait) until it ends, or for timeout_s;
# prints its last state.
wait_for_job() {
  local job=$1 state=""
  for _ in $(seq "$(($2 * 5))"); do
    state=$(scontrol show job "$job" -o | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    case $state in
      PENDING | RUNNING | CONFIGURING | COMPLETING) sleep 0.2 ;;
      *) break ;;
    esac
  done
  echo "$state"
}

# Every pipeline and seed once in the merged trials; each part's manifest is
# its array task's shard of the same experiment, and the merged one has it all.
check_merged() {
  python3 - "$work" << 'EOF'
import collections, csv, json, sys
work = sys.argv[1]
rows = list(csv.DictReader(open(f"{work}/merged/trials.csv")))
seen = collections.Counter((r["pipeline"], int(r["seed"])) for r in rows)
want = {(p, s) for p in ("p1", "ramp60") for s in (5,)}
assert set(seen) == want, f"merged trials {sorted(seen)}, want {sorted(want)}"
assert all(n == 1 for n in seen.values()), f"a trial twice: {seen}"
merged = json.load(open(f"{work}/merged/manifest.json"))
for i in (0, 1):
    part = json.load(open(f"{work}/parts/part{i}/manifest.json"))
    shard = {"index": i, "count": 2, "from": "SLURM_ARRAY_TASK_ID"}
    assert part["shard"] == shard, f"part{i} shard {part['shard']}, want {shard}"
    assert part["experiment"] == merged["experiment"], f"part{i}: another experiment"
    assert part["robot_configs"] == merged["robot_configs"], f"part{i}: other robot configs"
assert merged["experiment"]["source"]["kind"] == "scenario", merged["experiment"]
assert merged["experiment"]["pipelines"] == ["p1", "ramp60"], merged["experiment"]
assert merged["experiment"]["trials"] == 1 and merged["experiment"]["first_seed"] == 5, merged["experiment"]
print(f"merged: {len(rows)} trials, every pipeline and seed once; manifests agree")
EOF
}

start_munge
start_slurm
submit_experiment
grep -q "shard 0/2 from SLURM_ARRAY_TASK_ID" "$work/task-0.log" || fail "task 0 did not run shard 0/2"
grep -q "shard 1/2 from SLURM_ARRAY_TASK_ID" "$work/task-1.log" || fail "task 1 did not run shard 1/2"
check_merged
