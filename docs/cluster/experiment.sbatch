#!/usr/bin/env bash
# One ramp-sim experiment as a Slurm job array: array task i runs shard i of N
# (ramp-sim takes the shard from SLURM_ARRAY_TASK_ID, less SLURM_ARRAY_TASK_MIN,
# of SLURM_ARRAY_TASK_COUNT), each into its own part directory. Every trial's
# row is in the part's trials.csv as soon as it ends and the task runs with
# --resume, so a pre-empted or requeued task runs only the trials it had not
# finished. From the repository root, with ramp-sim built:
#   sbatch --array=0-7 docs/cluster/experiment.sbatch
#   sbatch --dependency=afterok:JOBID --wrap \
#     'build/bin/ramp-sim merge --out out/hill30 out/hill30-parts/part*'
# merge refuses parts of different manifests, a trial twice or a trial missing
# (then rerun that task: `sbatch --array=I docs/cluster/experiment.sbatch`).
# The experiment is chosen by the environment (sbatch --export=ALL,TRIALS=50 ...).
#SBATCH --job-name=ramp-experiment
#SBATCH --array=0-7
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=08:00:00
#SBATCH --requeue
#SBATCH --output=ramp-experiment-%A_%a.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
ramp_sim=${RAMP_SIM:-build/bin/ramp-sim}
source_args=${SOURCE_ARGS:---scenario config/scenarios/hill30.yaml}  # or --family FILE
pipelines=${PIPELINES:-p1,p2,p3,ramp25,ramp60,ramp75}
parts=${PARTS:-out/hill30-parts}
# shellcheck disable=SC2086  # source_args is two words
exec "$ramp_sim" experiment $source_args --pipelines "$pipelines" --trials "${TRIALS:-300}" \
  --seed "${SEED:-1}" --jobs "${SLURM_CPUS_PER_TASK:-0}" --no-figures --resume \
  --out "$parts/part${SLURM_ARRAY_TASK_ID:?run it with sbatch --array}"
