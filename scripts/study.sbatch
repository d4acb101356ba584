#!/usr/bin/env bash
# A study as a Slurm job array: each array task runs one shard of the study's points
# (microlift study --shard slurm), into a folder of its own; merge them afterwards:
#
#   sbatch --array=0-9 scripts/study.sbatch paper-claims runs/pc
#   microlift study merge runs/pc/shard-* --out runs/pc/all
#
# STUDY is a built-in study or an INI file (on a filesystem the nodes share, like OUTBASE);
# the array's task ids must be consecutive (0-9 or 1-10): shard = id - min + 1 of count.
# MICROLIFT names the binary (default: microlift on the PATH). Each task runs as many points
# at once as it has CPUs (--cpus-per-task). A task that is killed or times out loses only
# its running points: submit the same array again and each shard goes on where it stopped.
#SBATCH --job-name=microlift-study
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=microlift-study-%A_%a.log
set -euo pipefail
study="${1:?usage: sbatch --array=0-N scripts/study.sbatch STUDY OUTBASE}"
base="${2:?usage: sbatch --array=0-N scripts/study.sbatch STUDY OUTBASE}"
bin="${MICROLIFT:-microlift}"
mkdir -p "$base"
exec "$bin" study "$study" --shard slurm --out "$base/shard-$SLURM_ARRAY_TASK_ID" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
