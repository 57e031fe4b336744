#!/bin/bash
# A large damping/stiffness study as a Slurm job array: each task computes one
# shard of the parameter grid; the shards concatenated in task order are
# byte-identical to the single-machine output (ridefrf sweep --shard).
#
#   sbatch --array=1-64 examples/slurm/study.sbatch
#   sh examples/slurm/merge.sh 64 > study.dat      # after the array finishes
#
#SBATCH --job-name=ridefrf-study
#SBATCH --output=shard-%a.log
#SBATCH --time=00:30:00
#SBATCH --cpus-per-task=1
#SBATCH --mem=100M
set -eu
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
i=${SLURM_ARRAY_TASK_ID:?}
mkdir -p shards
# 200 x 200 = 40000 curves of 1000 frequencies each
./build/ridefrf sweep examples/rmit_quarter.car \
    --param cs=500:5000:200 --param ks=10000:40000:200 \
    --grid log:0.1:100:1000 --outputs zs_acc,travel,tire_force \
    --shard "$i/$n" > "shards/$(printf '%05d' "$i").dat"
