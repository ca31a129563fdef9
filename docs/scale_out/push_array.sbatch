#!/usr/bin/env bash
# A push-recovery sweep as a Slurm job array: task K of N runs every N-th trial
# (`latentwalk push --shard K/N`) into its own directory; a last job joins them with
# `latentwalk merge`. Submit from the repository (after ./setup.sh):
#
#   sbatch --array=0-15 docs/scale_out/push_array.sbatch            # 16 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/latentwalk merge out/push_shards/shard_* --out out/push_merged"
#
# Everything after the script's name is passed to `latentwalk push` (robot, methods, impulses,
# --randomize ...); LATENTWALK (the binary) and PUSH_OUT (the shards' parent directory) may be
# set in the environment. The same sweep run as one process gives exactly the merged results.
#SBATCH --job-name=latentwalk-push
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=push_%A_%a.log
set -euo pipefail
lw="${LATENTWALK:-build/latentwalk}"
out="${PUSH_OUT:-out/push_shards}"
task="${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N}"
count="${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=0-N}"
mkdir -p "$out"
"$lw" push --shard "$((task + 1))/$count" --threads "${SLURM_CPUS_PER_TASK:-2}" --out "$out/shard_$task" "$@"
