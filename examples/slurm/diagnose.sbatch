#!/bin/bash
# Many diagnoses as a Slurm job array: each task runs one shard of the cases
# of a list (ridefrf diagnose --batch LIST --shard i/n, one diagnosis a line);
# the shards concatenated in task order are byte-identical to the whole
# batch run on one machine.
#
#   sbatch --array=1-16 examples/slurm/diagnose.sbatch examples/diagnose_batch.txt
#   sh examples/slurm/merge.sh 16 shards diag > batch.txt   # after the array
#
# The first argument is the list (default examples/diagnose_batch.txt),
# relative to the submission directory like the paths in it; further
# arguments (e.g. --json) go to every case. RIDEFRF names the binary
# (default ./build/ridefrf). Each task runs its cases on --cpus-per-task
# threads and writes shards/NNNNN.diag only when its shard is complete, so
# that merge.sh reports a failed task as a missing shard. tests/cli_slurm.sh
# runs this script under a real slurmctld/slurmd.
#
#SBATCH --job-name=ridefrf-diagnose
#SBATCH --output=diagnose-%a.log
#SBATCH --time=00:30:00
#SBATCH --cpus-per-task=1
#SBATCH --mem=500M
set -eu
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
i=${SLURM_ARRAY_TASK_ID:?}
bin=${RIDEFRF:-./build/ridefrf}
list=${1:-examples/diagnose_batch.txt}
[ $# -gt 0 ] && shift
out="shards/$(printf '%05d' "$i").diag"
mkdir -p shards
"$bin" diagnose --batch "$list" "$@" --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK:-1}" \
    > "$out.part"
mv "$out.part" "$out"
