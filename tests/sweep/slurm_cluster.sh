# A one-node Slurm on loopback for the sweep tests (../shared/SLURM.md), sourced by
# sweep_cli.sh. slurm_start DIR writes a munge key and a slurm.conf under DIR, starts munged (as
# the munge user), slurmctld and slurmd in the foreground in the background, remembers their pids
# and waits until the node is idle; slurm_stop stops exactly those processes (call it from a
# trap). Ports 16817/16818; every file under DIR.
SLURM_PIDS=()

slurm_binaries_missing() {
  local b missing=()
  for b in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] || missing+=("$b")
  done
  [ ${#missing[@]} -gt 0 ] && echo "${missing[*]}"
  return 0
}

slurm_stop() {
  local p
  for p in "${SLURM_PIDS[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${SLURM_PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  SLURM_PIDS=()
}

slurm_start() {
  local d=$1
  export PATH="$PATH:/usr/sbin"
  # munged wants its key private and its socket's folder open to all.
  mkdir -p "$d/munge" "$d/munge-run" "$d/state" "$d/spool"
  chmod 755 "$d" "$d/munge-run"
  chmod 700 "$d/munge"
  head -c 1024 /dev/urandom > "$d/munge/munge.key"
  chmod 0400 "$d/munge/munge.key"
  chown -R munge:munge "$d/munge" "$d/munge-run"
  runuser -u munge -- munged --foreground --num-threads=2 --key-file="$d/munge/munge.key" \
    --socket="$d/munge-run/munge.socket" --pid-file="$d/munge-run/munged.pid" \
    --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" > "$d/munged.stdout" 2>&1 &
  SLURM_PIDS+=($!)
  for _ in $(seq 100); do [ -S "$d/munge-run/munge.socket" ] && break; sleep 0.1; done
  [ -S "$d/munge-run/munge.socket" ] || { echo "munged did not start"; cat "$d/munged.stdout"; return 1; }
  cat > "$d/slurm.conf" <<CONF
ClusterName=lagrtest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge-run/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$d/slurm.conf"
  slurmctld -D -c > "$d/slurmctld.stdout" 2>&1 &
  SLURM_PIDS+=($!)
  slurmd -D -N localhost > "$d/slurmd.stdout" 2>&1 &
  SLURM_PIDS+=($!)
  for _ in $(seq 200); do
    sinfo -h -o '%T' 2>/dev/null | grep -qx idle && return 0
    sleep 0.2
  done
  echo "the node did not become idle"; sinfo 2>&1; tail -20 "$d/slurmctld.log" "$d/slurmd.log"
  return 1
}
