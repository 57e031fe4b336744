#!/bin/bash
# A large damping/stiffness study as a Slurm job array: each task computes one
# shard of the parameter grid; the shards concatenated in task order are
# byte-identical to the single-machine output (ridefrf sweep --shard).
#
#   sbatch --array=1-64 examples/slurm/study.sbatch
#   sh examples/slurm/merge.sh 64 > study.dat      # after the array finishes
#
# Arguments after the script replace the study (MODEL and sweep options, as
# for ridefrf sweep, without --shard); RIDEFRF names the binary (default
# ./build/ridefrf, relative to the submission directory); shards go to
# shards/ there, each computed on --cpus-per-task threads. tests/cli_slurm.sh runs this script under a real
# slurmctld/slurmd with a small study.
#
#SBATCH --job-name=ridefrf-study
#SBATCH --output=shard-%a.log
#SBATCH --time=00:30:00
#SBATCH --cpus-per-task=1
#SBATCH --mem=100M
set -eu
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
i=${SLURM_ARRAY_TASK_ID:?}
bin=${RIDEFRF:-./build/ridefrf}
if [ $# -eq 0 ]; then
    # 200 x 200 = 40000 curves of 1000 frequencies each
    set -- examples/rmit_quarter.car \
        --param cs=500:5000:200 --param ks=10000:40000:200 \
        --grid log:0.1:100:1000 --outputs zs_acc,travel,tire_force
fi
mkdir -p shards
"$bin" sweep "$@" --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK:-1}" \
    > "shards/$(printf '%05d' "$i").dat"
