#!/usr/bin/env bash
# A farm bake on a real Slurm cluster: a single-node cluster from Debian's
# slurm-wlm and munge (installed if absent and we are root), started in a
# temporary folder without systemd (a generated munge key, a slurm.conf naming
# this host and its CPUs, munged, slurmctld and slurmd as this user), then
# scripts/tools/slurm_bake.sh bakes two bundled characters in several chunks and the
# merged folders must be byte for byte the one-machine bake (and volskin diff
# exit 0 at tolerance 0). Stops the daemons it started.
#
#   scripts/ci/test_slurm.sh [VOLSKIN]     (default build/bin/volskin)
#
# Exit 0 passed, 1 failed, 77 skipped (ctest's SKIP_RETURN_CODE) with the reason
# printed: the packages cannot be installed or the daemons do not start.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
volskin="$(cd "$(dirname "${1:-$root/build/bin/volskin}")" && pwd)/$(basename "${1:-volskin}")"
skip() { echo "SKIPPED: slurm farm test: $*"; exit 77; }
fail() { echo "FAILED: slurm farm test: $*"; exit 1; }
[[ -x "$volskin" ]] || fail "no volskin binary at $volskin"

if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  [[ "$(id -u)" == 0 ]] || skip "slurm-wlm and munge are not installed (and installing them needs root)"
  install() { DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge; }
  install > /tmp/volskin_slurm_install.log 2>&1 ||
    { apt-get update >> /tmp/volskin_slurm_install.log 2>&1 && install >> /tmp/volskin_slurm_install.log 2>&1; } ||
    skip "cannot install slurm-wlm and munge (see /tmp/volskin_slurm_install.log)"
fi

T="$(mktemp -d /tmp/volskin_slurm.XXXXXX)"
export SLURM_CONF="$T/slurm.conf"
pids=()
cleanup() {
  scancel --full --user="$(id -un)" > /dev/null 2>&1
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  [[ -f "$T/munged.pid" ]] && kill "$(cat "$T/munged.pid")" 2> /dev/null
  sleep 1
  rm -rf "$T"
}
trap cleanup EXIT
logs() { tail -n 20 "$T"/*.log 2> /dev/null; }

mkdir -p "$T/state" "$T/spool"
mungekey -c -k "$T/munge.key" > /dev/null 2>&1 || dd if=/dev/urandom of="$T/munge.key" bs=1 count=1024 2> /dev/null
chmod 600 "$T/munge.key"
munged -f --socket="$T/munge.sock" --key-file="$T/munge.key" --log-file="$T/munged.log" --pid-file="$T/munged.pid" \
  --seed-file="$T/munged.seed" || skip "munged does not start: $(tail -n 3 "$T/munged.log" 2> /dev/null)"

host="$(hostname -s)" user="$(id -un)"
memory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 2048))
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
cat > "$SLURM_CONF" << EOF
ClusterName=volskintest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$T/munge.sock
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$memory State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -c > "$T/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D > "$T/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
  sinfo -h -o %t 2> /dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %t 2> /dev/null | grep -q idle || { logs; skip "slurmctld and slurmd did not come up in 30 s"; }

inputs=("$root/testdata/elbow.gltf" "$root/testdata/arm.glb")
"$volskin" bake -q "${inputs[@]}" -o "$T/one" --fps 24 || fail "the one-machine bake failed"
start=$(date +%s.%N)
VOLSKIN="$volskin" timeout 300 "$root/scripts/tools/slurm_bake.sh" "${inputs[@]}" -o "$T/farm" --chunk 8 --wait --fps 24 \
  || { logs; tail -n 5 "$T"/farm/slurm-*.out; fail "slurm_bake.sh failed"; }
seconds=$(python3 -c "import time; print(f'{time.time() - $start:.1f}')")
tasks=$(($(wc -l < "$T/farm/plan.jsonl") - 1))
((tasks >= 4)) || fail "only $tasks tasks: the chunks were meant to be several per character"
for name in elbow arm; do
  diff -r "$T/farm/$name" "$T/one/$name" || fail "$name: the merged farm bake is not the one-machine bake byte for byte"
  "$volskin" diff "$T/farm/$name" "$T/one/$name" --tolerance-position 0 --tolerance-volume 0 > /dev/null ||
    fail "$name: volskin diff at tolerance 0 says they differ"
done
echo "slurm farm bake: $tasks tasks of 2 characters on $host ($(nproc) CPUs) in $seconds s, merged = one-machine bake"
echo "1 passed, 0 failed"
