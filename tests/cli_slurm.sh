#!/bin/sh
# examples/slurm on the real engine:
#   1. shards written as the job-array script names them, merged by
#      merge.sh, equal the unsharded sweep byte for byte; a missing shard is
#      an error;
#   2. a single-node Slurm cluster on this machine (munged, slurmctld and
#      slurmd on 127.0.0.1 with a generated slurm.conf in the scratch dir,
#      ports picked free): study.sbatch submitted as a job array with
#      sbatch --wait, merged, compared with the single-machine result;
#   3. the same shards through GNU parallel.
# Without the packages (Debian slurm-wlm, munge, parallel; .ci/run installs
# them) 2 and 3 are counted and printed as skipped. Every wait has a
# timeout; the daemons are stopped (by their pid files) and the scratch dir
# removed on any exit.
. tests/lib.sh
m=examples/rmit_quarter.car
study="$m --param cs=500:5000:7 --param ks=15000:30000:2 --grid log:0.5:30:50"
# shellcheck disable=SC2086
"$bin" sweep $study >"$tmp/one.dat"
mkdir "$tmp/shards"
for i in 1 2 3 4 5; do
    # shellcheck disable=SC2086
    "$bin" sweep $study --shard $i/5 >"$tmp/shards/$(printf %05d $i).dat"
done
if sh examples/slurm/merge.sh 5 "$tmp/shards" | cmp -s - "$tmp/one.dat"; then ok; else bad "merged shards differ"; fi
rm "$tmp/shards/00003.dat"
if sh examples/slurm/merge.sh 5 "$tmp/shards" >/dev/null 2>&1; then bad "missing shard not reported"; else ok; fi

abs_bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
repo=$(pwd)
# the jobs run in a scratch dir where examples/ is the repository's, so that
# their arguments (and the model path in the header) are the same as above
work="$tmp/work"
mkdir -p "$work" && ln -s "$repo/examples" "$work/examples"

# ---- 2. Slurm -------------------------------------------------------------
slurm_dir="$tmp/slurm"
stop_cluster() {
    [ -d "$slurm_dir" ] || return 0
    if [ -f "$slurm_dir/slurmctld.pid" ]; then   # no job left behind
        SLURM_CONF="$slurm_dir/slurm.conf" timeout 10 scancel --full -u "$(id -un)" >/dev/null 2>&1
    fi
    for f in slurmd.pid slurmctld.pid munge/munged.pid; do
        [ -f "$slurm_dir/$f" ] || continue
        p=$(cat "$slurm_dir/$f" 2>/dev/null)
        [ -n "$p" ] || continue
        kill "$p" 2>/dev/null
        k=0
        while kill -0 "$p" 2>/dev/null && [ $k -lt 50 ]; do sleep 0.1; k=$((k + 1)); done
        kill -9 "$p" 2>/dev/null
    done
}
trap 'stop_cluster; rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM HUP

# a free TCP port on 127.0.0.1, from 20000-59999
free_port() {
    while :; do
        port=$(( $(od -An -N2 -tu2 /dev/urandom | tr -d ' ') % 40000 + 20000 ))
        ss -Hltn "sport = :$port" 2>/dev/null | grep -q . || { echo $port; return; }
    done
}

start_cluster() {
    mkdir -p "$slurm_dir/munge" "$slurm_dir/state" "$slurm_dir/spool" || return 1
    chmod 700 "$slurm_dir/munge"
    dd if=/dev/urandom of="$slurm_dir/munge/munge.key" bs=1024 count=1 2>/dev/null || return 1
    chmod 600 "$slurm_dir/munge/munge.key"
    timeout 20 munged --force -S "$slurm_dir/munge/sock" --key-file="$slurm_dir/munge/munge.key" \
        --pid-file="$slurm_dir/munge/munged.pid" --log-file="$slurm_dir/munge/munged.log" \
        --seed-file="$slurm_dir/munge/seed" || { echo "munged did not start" >&2; return 1; }
    node=rftest$$
    p1=$(free_port); p2=$(free_port)
    cat >"$slurm_dir/slurm.conf" <<EOF
ClusterName=ridefrftest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$p1
SlurmdPort=$p2
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$slurm_dir/munge/sock
StateSaveLocation=$slurm_dir/state
SlurmdSpoolDir=$slurm_dir/spool/%n
SlurmctldPidFile=$slurm_dir/slurmctld.pid
SlurmdPidFile=$slurm_dir/slurmd.pid
SlurmctldLogFile=$slurm_dir/slurmctld.log
SlurmdLogFile=$slurm_dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
InactiveLimit=0
KillWait=5
NodeName=$node NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=500 State=UNKNOWN
PartitionName=ridefrftest Nodes=$node Default=YES MaxTime=30 State=UP
EOF
    export SLURM_CONF="$slurm_dir/slurm.conf"
    timeout 30 slurmctld -f "$SLURM_CONF" || { echo "slurmctld did not start" >&2; return 1; }
    timeout 30 slurmd -f "$SLURM_CONF" -N "$node" || { echo "slurmd did not start" >&2; return 1; }
    k=0   # the node idle within 60 s
    while [ $k -lt 60 ]; do
        st=$(timeout 5 sinfo -h -n "$node" -o %T 2>/dev/null)
        [ "$st" = idle ] && return 0
        sleep 1; k=$((k + 1))
    done
    echo "node $node not idle after 60 s (state '$st')" >&2
    return 1
}

cluster_logs() {
    for f in slurmctld.log slurmd.log munge/munged.log; do
        [ -f "$slurm_dir/$f" ] && { echo "--- $f"; tail -15 "$slurm_dir/$f"; } >&2
    done
}

if ! command -v munged >/dev/null 2>&1 || ! command -v slurmctld >/dev/null 2>&1 ||
   ! command -v slurmd >/dev/null 2>&1 || ! command -v sbatch >/dev/null 2>&1; then
    skipped "Slurm job array: slurm-wlm and munge not installed (apt-get install slurm-wlm munge)"
elif ! start_cluster; then
    bad "single-node Slurm cluster did not start"; cluster_logs
else
    # shellcheck disable=SC2086
    if (cd "$work" && RIDEFRF="$abs_bin" timeout 300 sbatch --wait --quiet --array=1-5 \
            --output="$work/shard-%a.log" examples/slurm/study.sbatch $study) \
            >"$tmp/sbatch.out" 2>&1; then
        if sh examples/slurm/merge.sh 5 "$work/shards" | cmp -s - "$tmp/one.dat"; then ok
        else bad "Slurm job array: merged shards differ from the single-machine sweep"; fi
    else
        bad "Slurm job array failed or timed out: $(head -c 300 "$tmp/sbatch.out")"
        cat "$work"/shard-*.log >&2 2>/dev/null; cluster_logs
    fi
    n=$(ls "$work"/shard-*.log 2>/dev/null | wc -l)
    if [ "$n" -eq 5 ]; then ok; else bad "Slurm job array: $n task logs, want 5"; fi
fi
stop_cluster

# ---- 3. GNU parallel ------------------------------------------------------
if ! command -v parallel >/dev/null 2>&1 || ! parallel --version 2>/dev/null | grep -q GNU; then
    skipped "GNU parallel not installed (apt-get install parallel)"
else
    mkdir -p "$tmp/par"
    if (cd "$work" && seq 5 | timeout 120 parallel --will-cite -j 2 --halt now,fail=1 \
            "$abs_bin sweep $study --shard {}/5 > $tmp/par/\$(printf %05d {}).dat") 2>"$tmp/par.err"
    then
        if sh examples/slurm/merge.sh 5 "$tmp/par" | cmp -s - "$tmp/one.dat"; then ok
        else bad "GNU parallel: merged shards differ from the single-machine sweep"; fi
    else
        bad "GNU parallel run failed: $(head -c 300 "$tmp/par.err")"
    fi
fi
summary
