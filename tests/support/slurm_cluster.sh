#!/bin/bash
# A one-node SLURM cluster for the tests, as root and without systemd:
#   slurm_cluster.sh up DIR     munged (as the munge user, if none runs), slurmctld and slurmd
#                               (as root) with DIR/slurm.conf; waits until the node is idle
#   slurm_cluster.sh down DIR   stops what `up` started, by pid
# Clients use SLURM_CONF=DIR/slurm.conf.
set -euo pipefail
cmd=$1 D=$2
case "$cmd" in
up)
    mkdir -p "$D/state" "$D/spool" "$D/log" /run/munge
    chown munge:munge /run/munge
    if ! pgrep -x munged > /dev/null; then
        runuser -u munge -- /usr/sbin/munged
        for i in $(seq 50); do [ -f /run/munge/munged.pid ] && break; sleep 0.1; done
        cp /run/munge/munged.pid "$D/munged.pid"
    fi
    host=$(hostname -s)
    cat > "$D/slurm.conf" <<EOC
ClusterName=tabortest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SlurmctldPort=16817
SlurmdPort=16818
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOC
    export SLURM_CONF="$D/slurm.conf"
    /usr/sbin/slurmctld -f "$D/slurm.conf"
    /usr/sbin/slurmd -f "$D/slurm.conf"
    for i in $(seq 100); do
        sinfo -h -o %T 2>/dev/null | grep -q idle && exit 0
        sleep 0.2
    done
    echo "slurm_cluster.sh: the node did not become idle; logs in $D/log" >&2
    exit 1
    ;;
down)
    for f in slurmd slurmctld munged; do
        [ -f "$D/$f.pid" ] || continue
        pid=$(cat "$D/$f.pid")
        kill "$pid" 2> /dev/null || continue
        for i in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2> /dev/null || true
    done
    ;;
*) echo "usage: slurm_cluster.sh up|down DIR" >&2; exit 2 ;;
esac
