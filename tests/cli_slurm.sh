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
# The same three for a batch of diagnoses (diagnose --batch, diagnose.sbatch,
# merge.sh with the diag extension): shards by hand in several splits, the
# job array and GNU parallel all equal the unsharded batch, and that equals
# each line diagnosed on its own; -j 2 changes no byte.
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

# ---- 1b. diagnose --batch, sharded by hand ----------------------------------
list=examples/diagnose_batch.txt
"$bin" diagnose --batch $list -j 1 >"$tmp/batch.txt" || bad "diagnose --batch failed"
"$bin" diagnose --batch $list --json -j 1 >"$tmp/batch.jsonl" || bad "diagnose --batch --json failed"
# what the batch must equal: each line as its own diagnose run, under its header
k=0; n=0
while IFS= read -r line; do
    n=$((n + 1))
    words=$(printf '%s\n' "$line" | sed 's/^[[:blank:]]*#.*//; s/[[:blank:]]#.*//')
    set -f; set -- $words; set +f
    [ $# -eq 0 ] && continue
    k=$((k + 1))
    [ $k -gt 1 ] && echo
    echo "# case $k ($list line $n): $*"
    "$bin" diagnose "$@" -j 1
done <$list >"$tmp/expect.txt"
ncase=$k
if [ "$ncase" -ge 7 ] && cmp -s "$tmp/batch.txt" "$tmp/expect.txt"; then ok
else bad "diagnose --batch ($ncase cases) differs from its lines run one by one"; fi
if [ "$(grep -c '^{"batch": {"case": [0-9]*, "list": "examples/diagnose_batch.txt", "line": [0-9]*, "args": \[.*\], "status": 0}, "[a-z_]*": ' "$tmp/batch.jsonl")" -eq "$ncase" ] &&
   [ "$(wc -l <"$tmp/batch.jsonl")" -eq "$ncase" ]; then ok
else bad "diagnose --batch --json: not one JSON line per case: $(head -c 300 "$tmp/batch.jsonl")"; fi
"$bin" diagnose --batch $list -j 2 | cmp -s - "$tmp/batch.txt" && ok || bad "diagnose --batch: -j 2 differs from -j 1"
# its captures go to $TMPDIR and leave nothing there; one it cannot write to fails cleanly
mkdir "$tmp/td"
TMPDIR="$tmp/td" "$bin" diagnose --batch $list --shard 1/3 -j 1 >"$tmp/td.out" 2>/dev/null
if [ $? -eq 0 ] && [ -z "$(ls -A "$tmp/td")" ] && [ -s "$tmp/td.out" ] &&
   head -c "$(wc -c <"$tmp/td.out")" "$tmp/batch.txt" | cmp -s - "$tmp/td.out"; then ok
else bad "diagnose --batch with TMPDIR: output or leftovers wrong"; fi
TMPDIR="$tmp/no-such-dir" "$bin" diagnose --batch $list --shard 1/3 -j 1 >"$tmp/td.out" 2>"$tmp/td.err"
if [ $? -ne 0 ] && grep -q "cannot make a temporary file" "$tmp/td.err"; then ok
else bad "diagnose --batch: an unwritable TMPDIR not reported: $(cat "$tmp/td.err")"; fi
for split in 3 4 10; do   # 10 > the cases: some shards are empty
    mkdir -p "$tmp/d$split"
    i=1
    while [ $i -le $split ]; do
        "$bin" diagnose --batch $list --shard $i/$split -j 1 >"$tmp/d$split/$(printf %05d $i).diag"
        "$bin" diagnose --batch $list --json --shard $i/$split -j 1 >"$tmp/d$split/$(printf %05d $i).json"
        i=$((i + 1))
    done
    sh examples/slurm/merge.sh $split "$tmp/d$split" diag | cmp -s - "$tmp/batch.txt" &&
        ok || bad "diagnose --batch: $split merged shards differ"
    sh examples/slurm/merge.sh $split "$tmp/d$split" json | cmp -s - "$tmp/batch.jsonl" &&
        ok || bad "diagnose --batch --json: $split merged shards differ"
done
# progress: a line per case on a terminal (util-linux script gives stderr
# one), nothing in a pipe; shard 2/3 of the 7 cases holds cases 4 and 5
if command -v script >/dev/null 2>&1; then
    timeout 120 script -qefc "$bin diagnose --batch $list --shard 2/3 -j 1 >/dev/null" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    if grep -q "ridefrf diagnose: case 4 of $ncase ($list line 13)" "$tmp/tty" &&
       grep -q "ridefrf diagnose: case 5 of $ncase ($list line 14)" "$tmp/tty" &&
       ! grep -q "case [1-36-9] of" "$tmp/tty"; then ok
    else bad "diagnose --batch: no progress per case on a terminal: $(tr '\r' '\n' <"$tmp/tty" | tail -3)"; fi
else
    bad "script (util-linux) missing: progress on a terminal not checked"
fi
"$bin" diagnose --batch $list --shard 2/3 -j 1 >/dev/null 2>"$tmp/err"
[ -s "$tmp/err" ] && bad "diagnose --batch: stderr in a pipe: $(head -c 200 "$tmp/err")" || ok
# diagnose.sbatch outside Slurm (its array variables set by hand): a shard
# file only from a task that completed, so a failed task is a missing shard
if command -v bash >/dev/null 2>&1; then
    mkdir -p "$tmp/task/examples"
    cp $list "$tmp/task/examples/" && ln -s "$(pwd)/tests" "$tmp/task/tests"
    printf '%s --candidate none\n' "$(sed -n 8p $list | cut -d' ' -f1,2)" >"$tmp/task/bad.txt"
    bin_abs=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
    (cd "$tmp/task" && SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_ID=2 RIDEFRF="$bin_abs" \
        bash "$OLDPWD/examples/slurm/diagnose.sbatch" $list) 2>/dev/null &&
        cmp -s "$tmp/task/shards/00002.diag" "$tmp/d3/00002.diag" &&
        ok || bad "diagnose.sbatch by hand: shard 2 of 3 differs"
    if (cd "$tmp/task" && SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_ID=3 RIDEFRF="$bin_abs" \
        bash "$OLDPWD/examples/slurm/diagnose.sbatch" bad.txt) 2>/dev/null ||
       [ -e "$tmp/task/shards/00003.diag" ]; then bad "diagnose.sbatch: a failed task left a shard"
    else ok; fi
else
    bad "bash missing: diagnose.sbatch not run by hand"
fi
rm "$tmp/d3/00002.diag"
if sh examples/slurm/merge.sh 3 "$tmp/d3" diag >/dev/null 2>&1; then bad "missing diagnosis shard not reported"; else ok; fi

abs_bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
repo=$(pwd)
# the jobs run in a scratch dir where examples/ is the repository's, so that
# their arguments (and the model path in the header) are the same as above
work="$tmp/work"
mkdir -p "$work" && ln -s "$repo/examples" "$work/examples" && ln -s "$repo/tests" "$work/tests"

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
    if (cd "$work" && RIDEFRF="$abs_bin" timeout 300 sbatch --wait --quiet --array=1-3 \
            --output="$work/diagnose-%a.log" examples/slurm/diagnose.sbatch $list) \
            >"$tmp/sbatch.out" 2>&1; then
        if sh examples/slurm/merge.sh 3 "$work/shards" diag | cmp -s - "$tmp/batch.txt"; then ok
        else bad "Slurm job array: merged diagnoses differ from the single-machine batch"; fi
    else
        bad "Slurm diagnosis array failed or timed out: $(head -c 300 "$tmp/sbatch.out")"
        cat "$work"/diagnose-*.log >&2 2>/dev/null; cluster_logs
    fi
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
    if (cd "$work" && seq 4 | timeout 120 parallel --will-cite -j 2 --halt now,fail=1 \
            "$abs_bin diagnose --batch $list --shard {}/4 -j 1 > $tmp/par/\$(printf %05d {}).diag") 2>"$tmp/par.err"
    then
        if sh examples/slurm/merge.sh 4 "$tmp/par" diag | cmp -s - "$tmp/batch.txt"; then ok
        else bad "GNU parallel: merged diagnoses differ from the single-machine batch"; fi
    else
        bad "GNU parallel diagnosis run failed: $(head -c 300 "$tmp/par.err")"
    fi
fi
summary
