#!/bin/sh
# slurm-cluster.sh up|start|stop DIR - a private single-node Slurm cluster
# for the sweep test (tests/sweep.exp, docs/sweep.md).
#
# up: munged with its own key, slurmctld and slurmd (each in the
# foreground, -D, as this script's children), every socket, pid, log,
# state and spool file in DIR, private ports; waits until `scontrol ping`
# answers and the node is idle, writes DIR/ready, then waits on the
# daemons until they end (so they are reaped; the test runs `up` as its
# own child).  On failure it writes why to DIR/failed (with the last lines
# of the daemons' logs), stops what it started and exits 1.
# start: up in the background, returning once DIR/ready or DIR/failed is
# there (prints "export SLURM_CONF=DIR/slurm.conf").
# stop: each daemon by its PID (SIGTERM, SIGKILL after 10 s), then any
# slurmstepd left whose environment holds this cluster's SLURM_CONF (they
# outlive their slurmd and ignore SIGTERM).
#
# Needs root (SlurmUser=root) and Debian's slurmctld slurmd slurm-client
# munge (tools/deps.sh).
set -u

die() {
    {
        echo "slurm-cluster: $*"
        for f in munged slurmctld slurmd; do
            [ -f "$dir/$f.log" ] && { echo "--- $f.log:"; tail -n 5 "$dir/$f.log"; }
        done
    } > "$dir/failed.tmp"
    mv "$dir/failed.tmp" "$dir/failed"
    cat "$dir/failed" >&2
    stop_all
    exit 1
}

# is PID alive (a zombie is not)?
alive() {
    kill -0 "$1" 2>/dev/null || return 1
    st=$(sed -n 's/^[0-9]* (.*) \([A-Z]\).*/\1/p' "/proc/$1/stat" 2>/dev/null)
    [ "$st" != Z ] && [ "$st" != X ]
}

# each daemon: TERM at once, then KILL for those left after 10 s
stop_all() {
    pids=""
    for d in slurmd slurmctld munged; do
        f="$dir/$d.child"
        [ -f "$f" ] || continue
        p=$(cat "$f")
        rm -f "$f"
        kill -TERM "$p" 2>/dev/null && pids="$pids $p"
    done
    i=0
    while [ $i -lt 100 ]; do
        left=""
        for p in $pids; do alive "$p" && left="$left $p"; done
        [ -z "$left" ] && break
        sleep 0.1
        i=$((i + 1))
    done
    for p in $pids; do alive "$p" && kill -KILL "$p" 2>/dev/null; done
    # slurmstepd of this cluster's jobs: found by the SLURM_CONF in their environment
    for e in $(grep -lzxF "SLURM_CONF=$dir/slurm.conf" /proc/[0-9]*/environ 2>/dev/null); do
        p=${e#/proc/}
        p=${p%/environ}
        [ "$(cat "/proc/$p/comm" 2>/dev/null)" = slurmstepd ] && kill -KILL "$p" 2>/dev/null
    done
    return 0
}

[ $# -eq 2 ] || { echo "usage: slurm-cluster.sh up|start|stop DIR" >&2; exit 2; }
mkdir -p "$2" || exit 1
dir=$(cd "$2" && pwd)

case "$1" in
stop)
    stop_all
    exit 0
    ;;
start)
    rm -f "$dir/ready" "$dir/failed"
    sh "$0" up "$dir" > /dev/null 2>&1 &
    i=0
    while [ ! -f "$dir/ready" ] && [ ! -f "$dir/failed" ] && [ $i -lt 600 ]; do
        sleep 0.1
        i=$((i + 1))
    done
    [ -f "$dir/ready" ] && { echo "export SLURM_CONF=$dir/slurm.conf"; exit 0; }
    [ -f "$dir/failed" ] && { cat "$dir/failed" >&2; exit 1; }
    echo "slurm-cluster: not up after 60 s" >&2
    exit 1
    ;;
up) rm -f "$dir/ready" "$dir/failed" ;;
*) echo "usage: slurm-cluster.sh up|start|stop DIR" >&2; exit 2 ;;
esac

[ "$(id -u)" -eq 0 ] || die "needs root (SlurmUser=root, as in CI)"
for p in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || die "'$p' is not installed (tools/deps.sh installs slurmctld slurmd slurm-client munge)"
done
PATH=$PATH:/usr/sbin

host=$(hostname -s 2>/dev/null || hostname)
cpus=$(nproc)
mem=$(free -m | awk '/^Mem:/ { print int($2 / 2) }')
# private ports from the process id (two consecutive ones)
base=$((20000 + ($$ % 20000) * 2))

mkdir -p "$dir/munge" "$dir/state" "$dir/spool" || die "cannot make $dir's directories"
chmod 755 "$dir" "$dir/munge"     # the socket directory: 700 fails "Socket is inaccessible"
rm -f "$dir/munge.key"
mungekey --create --keyfile="$dir/munge.key" >/dev/null 2>&1 || die "mungekey --create failed"
chmod 600 "$dir/munge.key"

munged --foreground --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" \
    >/dev/null 2>&1 &
echo $! > "$dir/munged.child"
i=0
while [ ! -S "$dir/munge/munge.socket" ] && [ $i -lt 50 ]; do
    kill -0 "$(cat "$dir/munged.child")" 2>/dev/null || die "munged ended at once"
    sleep 0.1
    i=$((i + 1))
done
[ -S "$dir/munge/munge.socket" ] || die "munged made no socket in 5 s"

cat > "$dir/slurm.conf" <<EOF
# a private single-node cluster (tests/slurm-cluster.sh)
ClusterName=gstest
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerParameters=sched_interval=1
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=gstest Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -D -i >/dev/null 2>&1 &
echo $! > "$dir/slurmctld.child"
i=0
until scontrol ping 2>/dev/null | grep -q UP; do
    kill -0 "$(cat "$dir/slurmctld.child")" 2>/dev/null || die "slurmctld ended at once"
    [ $i -lt 100 ] || die "slurmctld does not answer scontrol ping after 10 s"
    sleep 0.1
    i=$((i + 1))
done
slurmd -D >/dev/null 2>&1 &
echo $! > "$dir/slurmd.child"
i=0
until [ "$(sinfo -h -N -o %t 2>/dev/null)" = idle ]; do
    kill -0 "$(cat "$dir/slurmd.child")" 2>/dev/null || die "slurmd ended at once"
    [ $i -lt 200 ] || die "the node is not idle after 20 s (sinfo: $(sinfo -h -N -o %t 2>&1))"
    sleep 0.1
    i=$((i + 1))
done
echo ready > "$dir/ready"
# the daemons are ours: wait until stop ends them
wait
exit 0
