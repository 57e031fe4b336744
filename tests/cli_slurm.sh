#!/bin/sh
# examples/slurm: shards written as the job-array script names them, merged by
# merge.sh, equal the unsharded sweep byte for byte; a missing shard is an error.
. tests/lib.sh
m=examples/rmit_quarter.car
"$bin" sweep $m --param cs=500:5000:7 --param ks=15000:30000:2 --grid log:0.5:30:50 >"$tmp/one.dat"
mkdir "$tmp/shards"
for i in 1 2 3 4 5; do
    "$bin" sweep $m --param cs=500:5000:7 --param ks=15000:30000:2 --grid log:0.5:30:50 \
        --shard $i/5 >"$tmp/shards/$(printf %05d $i).dat"
done
if sh examples/slurm/merge.sh 5 "$tmp/shards" | cmp -s - "$tmp/one.dat"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: merged shards differ" >&2; fi
rm "$tmp/shards/00003.dat"
if sh examples/slurm/merge.sh 5 "$tmp/shards" >/dev/null 2>&1; then fail=$((fail + 1)); echo "FAIL: missing shard not reported" >&2; else pass=$((pass + 1)); fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
