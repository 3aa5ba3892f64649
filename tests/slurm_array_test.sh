#!/usr/bin/env bash
# docs/BATCH.md's Slurm job array against a real single-node Slurm (issue 16 item 9): munged,
# slurmctld and slurmd started here on localhost in a scratch folder (their own sockets, ports,
# state and logs; nothing of the system's configuration is used or changed), `sbatch --array`
# over a scene, every shard run by Slurm, and the cache compared byte for byte with one process.
#   tests/slurm_array_test.sh AOF_BINARY   (Debian: slurm-wlm and munge, scripts/setup.sh --test)
set -euo pipefail
aof=$(realpath "$1")
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" > /dev/null || { echo "slurm test: $tool not found (scripts/setup.sh --test installs slurm-wlm and munge)" >&2; exit 1; }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/aof-slurm.XXXXXX")
cleanup() {
  for pid in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2> /dev/null || true
  done
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
show_logs() {
  for log in "$work"/*.log; do echo "== $log" >&2; tail -n 20 "$log" >&2; done
}

# munge, on its own socket and key
mkdir -p "$work/munge"
chmod 755 "$work" "$work/munge"
mungekey --create --keyfile="$work/munge/munge.key" > /dev/null
munged --force --socket="$work/munge/munge.socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge/munge.seed"

# two free ports for slurmctld and slurmd
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)  # slurmctld serves only as the host it names
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" << EOF
ClusterName=aof-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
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
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld
slurmd -N "$node"
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || { echo "slurm test: the node did not come up (state '$state')" >&2; show_logs; exit 1; }

# A scene with four fields (three meshes and a second settings of one), each task a shard.
cat > "$work/scene.json" << 'EOF'
{
  "camera": {"eye": [0, 3, 6], "target": [0, 0.5, 0]},
  "ground": {"height": 0.0, "size": 14},
  "objects": [
    {"name": "torus", "mesh": "builtin:torus", "translation": [-2, 0.3, 0], "bake": {"preset": "draft"}},
    {"name": "torus again", "mesh": "builtin:torus", "translation": [2, 0.3, 0], "bake": {"preset": "draft"}},
    {"name": "torus finer", "mesh": "builtin:torus", "translation": [0, 0.3, 2], "bake": {"preset": "draft", "faceSize": 16}},
    {"name": "box", "mesh": "builtin:box", "translation": [0, 0.5, -2], "bake": {"preset": "draft"}},
    {"name": "sphere", "mesh": "builtin:sphere", "translation": [0, 1, 0], "bake": {"preset": "draft"}}
  ]
}
EOF
cat > "$work/bake.sbatch" << EOF
#!/bin/bash
#SBATCH --job-name=aof-bake
#SBATCH --array=0-2
#SBATCH --cpus-per-task=1
#SBATCH --output=$work/task-%a.out
#SBATCH --error=$work/task-%a.err
"$aof" bake "$work/scene.json" --cache "$work/slurm-cache" -q --json
EOF
if ! timeout "${SLURM_TEST_TIMEOUT:-300}" sbatch --wait --chdir="$work" "$work/bake.sbatch" > "$work/sbatch.txt"; then
  echo "slurm test: the array job failed" >&2
  cat "$work"/task-*.err >&2 || true
  show_logs
  exit 1
fi

"$aof" bake "$work/scene.json" --cache "$work/one-cache" -q --json > "$work/one.json"
python3 - "$work" << 'EOF'
import json, os, sys
work = sys.argv[1]
def fields(report):
    return sorted(item["cacheKey"] for item in report["fields"] if item["status"] == "baked")
single = json.load(open(os.path.join(work, "one.json")))
everything = fields(single)
assert len(everything) == 4, f"one process baked {len(everything)} fields, not 4"
done = []
for task in range(3):
    report = json.load(open(os.path.join(work, f"task-{task}.out")))
    assert report["shardIndex"] == task and report["shardCount"] == 3, f"task {task}: shard {report['shardIndex']} of {report['shardCount']}"
    done += fields(report)
assert sorted(done) == everything, f"the shards baked {sorted(done)}, one process {everything}"
print(f"slurm test: 3 array tasks baked {len(done)} fields as shards 0-2 of 3")
EOF
diff -r "$work/slurm-cache" "$work/one-cache" > /dev/null || { echo "slurm test: the caches differ" >&2; diff -rq "$work/slurm-cache" "$work/one-cache" >&2; exit 1; }
echo "slurm test: the Slurm array's cache is byte-identical to one process's ($(ls "$work/one-cache" | wc -l) files)"
