#!/usr/bin/env bash
# A single-node SLURM cluster on this machine, for tests/jobs/test_slurm_cluster.py (root, Debian 12, no systemd):
#   tests/slurm/cluster.sh start DIR   # install, start munged, mariadbd, slurmdbd, slurmctld, slurmd
#   tests/slurm/cluster.sh stop DIR    # stop each daemon by its own pid, newest first
# DIR holds the state, logs and pid files. Accounting runs on a local MariaDB: without it the
# executor plugin's sacct status checks fail and Snakemake waits forever. The account made is
# printed on the last line of `start` (ACCOUNT=...), to be passed as slurm_account.
set -euo pipefail
ACTION=${1:?start or stop}
DIR=$(realpath -m "${2:?state directory}")
ACCOUNT=drlbench
# The compiled-in location: the jobstep plugin strips SLURM_CONF inside jobs.
ETC=/etc/slurm
RUN=$DIR/run LOG=$DIR/log

# Poll `command` every 0.2 s for at most `seconds`; fail naming what never came up.
wait_for() {
  local seconds=$1 what=$2; shift 2
  local end=$((SECONDS + seconds))
  until "$@" >/dev/null 2>&1; do
    if ((SECONDS >= end)); then echo "cluster.sh: $what not up after ${seconds}s (logs in $LOG)" >&2; return 1; fi
    sleep 0.2
  done
}

# Stop the daemon whose pid is in $1, waiting at most 10 s before SIGKILL.
stop_pid() {
  local file=$1 pid
  [ -s "$file" ] || return 0
  pid=$(cat "$file")
  if kill "$pid" 2>/dev/null; then
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
  fi
  rm -f "$file"
}

stop() {
  stop_pid "$RUN/slurmd.pid"
  stop_pid "$RUN/slurmctld.pid"
  stop_pid "$RUN/slurmdbd.pid"
  stop_pid "$RUN/mariadbd.pid"
  stop_pid "$RUN/munged.pid"
  if [ -s "$RUN/mariadb-data" ]; then rm -rf "$(cat "$RUN/mariadb-data")" "$RUN/mariadb-data"; fi
}

start() {
  mkdir -p "$DIR"/{state,spool} "$RUN" "$LOG" "$ETC"
  if ! command -v slurmctld >/dev/null || ! command -v slurmdbd >/dev/null || ! command -v mariadbd >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge slurmdbd mariadb-server >"$LOG/apt.log" 2>&1 \
      || { apt-get update -q >>"$LOG/apt.log" 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge slurmdbd mariadb-server >>"$LOG/apt.log" 2>&1; }
  fi

  # munge: one key, munged as the munge user (it refuses root).
  if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge && chown munge:munge /run/munge
  su -s /bin/sh munge -c "/usr/sbin/munged --pid-file=/run/munge/munged.pid"
  wait_for 10 munged test -s /run/munge/munged.pid
  cp /run/munge/munged.pid "$RUN/munged.pid"
  wait_for 10 munge sh -c 'munge -n | unmunge'

  # MariaDB for slurmdbd, on localhost only, with a fresh data directory of its own (outside DIR,
  # which the mysql user may not be able to reach; removed by `stop`).
  local data
  data=$(mktemp -d /tmp/drlbench-mariadb.XXXXXX)
  echo "$data" >"$RUN/mariadb-data"
  mkdir -p /run/mysqld && chown mysql:mysql /run/mysqld "$data"
  mariadb-install-db --user=mysql --datadir="$data" --auth-root-authentication-method=socket >"$LOG/mariadb-install.log" 2>&1
  nohup /usr/sbin/mariadbd --user=mysql --datadir="$data" --bind-address=127.0.0.1 \
    --socket=/run/mysqld/mysqld.sock --pid-file="$data/mariadbd.pid" >"$LOG/mariadb.log" 2>&1 &
  echo $! >"$RUN/mariadbd.pid"
  wait_for 30 mariadbd mysqladmin --socket=/run/mysqld/mysqld.sock ping
  mysql --socket=/run/mysqld/mysqld.sock -e "CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY 'slurm';
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost'; FLUSH PRIVILEGES;"

  local host
  host=$(hostname -s)
  cat >"$ETC/slurmdbd.conf" <<CONF
AuthType=auth/munge
DbdHost=localhost
SlurmUser=root
PidFile=$RUN/slurmdbd.pid
LogFile=$LOG/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=localhost
StoragePort=3306
StorageUser=slurm
StoragePass=slurm
StorageLoc=slurm_acct_db
CONF
  chmod 600 "$ETC/slurmdbd.conf"  # slurmdbd refuses a file others can read
  # No cgroups here (no systemd): processes tracked by parent pid, no task containment. A low
  # KillWait, so that a cancelled job's processes are killed 2 s after its SIGTERM. A requeued job
# waits cred_expire + 1 s before it may start again (SLURM's default: 120 s). Partitions: debug
# (no limit), short (MaxTime 1 minute: a run trained over several allocations) and urgent,
# whose jobs preempt (cancel) the others'. Association and QOS limits are enforced (as on a site's
# cluster; a MaxWall set with sacctmgr applies at once, but AccountingStorageEnforce itself only on
# slurmctld's start), and jobs' comments, which name their runs, are kept in the accounting.
  cat >"$ETC/slurm.conf" <<CONF
ClusterName=drlbench
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$LOG/slurmctld.log
SlurmdLogFile=$LOG/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
KillWait=2
MinJobAge=300
AuthInfo=cred_expire=10
SchedulerParameters=sched_interval=5
PreemptType=preempt/partition_prio
PreemptMode=CANCEL
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStorageEnforce=associations,limits,qos
AccountingStoreFlags=job_comment
JobAcctGatherType=jobacct_gather/linux
$(slurmd -C | head -1) NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE PriorityTier=1 State=UP
PartitionName=short Nodes=ALL MaxTime=1 PriorityTier=1 State=UP
PartitionName=urgent Nodes=ALL MaxTime=INFINITE PriorityTier=2 State=UP
CONF

  slurmdbd
  wait_for 30 slurmdbd sacctmgr -n list cluster
  sacctmgr -i add cluster drlbench >/dev/null || true
  sacctmgr -i add account "$ACCOUNT" Description=drlbench Organization=drlbench >/dev/null || true
  sacctmgr -i add user root Account="$ACCOUNT" DefaultAccount="$ACCOUNT" >/dev/null || true
  slurmctld
  slurmd
  wait_for 30 "an idle node" sh -c 'sinfo -h -o %T | grep -qx idle'
  echo "ACCOUNT=$ACCOUNT PARTITION=debug SHORT=short URGENT=urgent"
}

case $ACTION in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
