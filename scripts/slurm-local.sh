#!/usr/bin/env bash
# A one-node Slurm cluster on this machine for as long as a command runs (the tests of `scr bench scenes
# --slurm`, issue 20; docs/scenes.md):
#   scripts/slurm-local.sh -- COMMAND [ARGS...]
# starts munged (its own key and socket), slurmctld and slurmd (Debian's slurm-wlm) with a slurm.conf written
# into a fresh temporary folder (this host as the only node with its real CPUs and memory, one partition
# "local", proctrack/linuxproc, task/none, cons_tres, free ports), runs COMMAND with SLURM_CONF pointing at it
# (so sbatch, squeue, sinfo reach this cluster), then stops every daemon it started (also on failure or a
# signal: a trap) and removes the folder. Exit status: COMMAND's; 77 with a line "slurm-local: cannot start:
# ..." on stderr when Slurm cannot start here (not installed, a daemon fails, the node does not come up), so a
# caller can skip. SCR_SLURM_KEEP=DIR copies the daemons' logs into DIR before the folder goes.
# Needs: slurm-wlm and munge (scripts/install-deps.sh --slurm). Runs the daemons as the current user (root in
# CI: SlurmUser=root).
set -uo pipefail

if [ "${1:-}" != "--" ] || [ $# -lt 2 ]; then
  echo "usage: scripts/slurm-local.sh -- COMMAND [ARGS...]" >&2
  exit 2
fi
shift

skip() {
  echo "slurm-local: cannot start: $*" >&2
  exit 77
}

for p in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$p" >/dev/null 2>&1 || skip "'$p' is not installed (scripts/install-deps.sh --slurm installs slurm-wlm and munge)"
done

tmp="$(mktemp -d /tmp/scr-slurm-XXXXXX)" || skip "no temporary folder"
pids=()
names=()
cleanup() {
  local i
  # Jobs still in this cluster's queue (a command that failed or was stopped) go first, so that no task
  # outlives the daemons.
  if [ ${#pids[@]} -ge 3 ] && [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
    scancel -u "$(id -un)" 2>/dev/null
    for _ in $(seq 1 50); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.2; done
    echo "slurm-local: cancelled the jobs left in the queue" >&2
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[$i]}" 2>/dev/null
  done
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    # Up to 10 s for each to end, then SIGKILL.
    for _ in $(seq 1 100); do kill -0 "${pids[$i]}" 2>/dev/null || break; sleep 0.1; done
    kill -9 "${pids[$i]}" 2>/dev/null && echo "slurm-local: ${names[$i]} (pid ${pids[$i]}) killed" >&2
    wait "${pids[$i]}" 2>/dev/null
  done
  [ ${#pids[@]} -gt 0 ] && echo "slurm-local: stopped ${names[*]} (pids ${pids[*]})" >&2
  if [ -n "${SCR_SLURM_KEEP:-}" ]; then mkdir -p "$SCR_SLURM_KEEP" && cp -r "$tmp/log/." "$SCR_SLURM_KEEP/" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# munged insists on "execute for all" along the socket's path and a key only its user can read.
chmod 711 "$tmp"
mkdir -m 755 "$tmp/sock"
mkdir -m 700 "$tmp/munge" "$tmp/log" "$tmp/state" "$tmp/spool"
mungekey -c -k "$tmp/munge/munge.key" >/dev/null 2>&1 || skip "mungekey could not create a key"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/sock/munge.socket"

# Two free TCP ports for slurmctld and slurmd.
used="$(ss -Htan 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)"
ports=()
for p in $(shuf -i 20000-59999 -n 50); do
  grep -qx "$p" <<<"$used" || ports+=("$p")
  [ ${#ports[@]} -ge 2 ] && break
done
[ ${#ports[@]} -ge 2 ] || skip "no free TCP port"

host="$(hostname -s)"
user="$(id -un)"
node="$(slurmd -C 2>/dev/null | head -n 1)"
case "$node" in NodeName=*) ;; *) skip "slurmd -C does not describe this node" ;; esac
# The node line as slurmd -C measures it (its real CPUs and memory), reachable on the loopback address.
node="$(sed -e "s/^NodeName=[^ ]*/NodeName=$host/" <<<"$node") NodeAddr=127.0.0.1 State=UNKNOWN"

export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=scrlocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
$node
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

start() {  # start NAME COMMAND...: in the foreground of a background job, so that its PID is ours
  local name="$1"
  shift
  "$@" >"$tmp/log/$name.out" 2>&1 &
  pids+=("$!")
  names+=("$name")
}
start munged munged -F -S "$socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed"
for _ in $(seq 1 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || skip "munged did not start: $(tail -n 3 "$tmp/log/munged.out" 2>/dev/null | tr '\n' ' ')"
start slurmctld slurmctld -D -f "$SLURM_CONF"
start slurmd slurmd -D -f "$SLURM_CONF"
echo "slurm-local: started munged (pid ${pids[0]}), slurmctld (pid ${pids[1]}), slurmd (pid ${pids[2]}); node $host, ports ${ports[*]}, SLURM_CONF=$SLURM_CONF" >&2

up=0
for _ in $(seq 1 100); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null | head -n 1)"
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  for i in 0 1 2; do kill -0 "${pids[$i]}" 2>/dev/null || break 2; done
  sleep 0.3
done
if [ "$up" != 1 ]; then
  why=""
  for f in slurmctld.out slurmd.out slurmctld.log slurmd.log; do
    [ -s "$tmp/log/$f" ] && why="$why [$f] $(grep -iE 'error|fatal' "$tmp/log/$f" | tail -n 2 | tr '\n' ' ')"
  done
  skip "the node did not come up (state '${state:-none}'):$why"
fi
echo "slurm-local: node $host is $state ($(sinfo -h -n "$host" -o '%c CPUs, %m MB'))" >&2

"$@"
rc=$?
exit "$rc"
