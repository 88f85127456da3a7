#!/usr/bin/env bash
# A vodoe sweep on a Slurm cluster: submitted as a job array it runs one shard per array task
# (`vodoe sweep SCENARIO --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT --out DIR --resume`,
# so a requeued or resubmitted task continues from its journals); submitted as a plain job —
# after the array, with a dependency — it merges the shards (`vodoe merge DIR --out MERGED`,
# MERGED = DIR by default: DIR/<variant>/results.h5, DIR/summary.csv, summary.h5, report.html).
#
#   array=$(sbatch --parsable --array=1-16 scripts/slurm/sweep.sbatch my.yaml runs/my)
#   sbatch --dependency=afterok:$array scripts/slurm/sweep.sbatch my.yaml runs/my
#
# Number the array from 1 (--array=1-N): the task id is the shard index I of I/N. Extra
# arguments after DIR [MERGED] go to `vodoe sweep` (e.g. --replicates 100; give the array and the
# merge job the same ones — the merge uses only --no-report). The environment
# variable VODOE names the vodoe executable (default: vodoe on PATH); VODOE_THREADS the threads
# per task (default: the task's CPUs, SLURM_CPUS_PER_TASK, else 1). Put the partition, time and
# memory on the sbatch line or in #SBATCH lines of a copy of this file (see README.md).
#SBATCH --job-name=vodoe-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
scenario=${1:?usage: sweep.sbatch SCENARIO DIR [MERGED] [vodoe sweep options]}
dir=${2:?usage: sweep.sbatch SCENARIO DIR [MERGED] [vodoe sweep options]}
shift 2
merged=$dir
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then merged=$1; shift; fi
vodoe=${VODOE:-vodoe}
threads=${VODOE_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  count=${SLURM_ARRAY_TASK_COUNT:?the array task count is not set; submit with --array=1-N}
  echo "vodoe sweep shard $SLURM_ARRAY_TASK_ID/$count of $scenario on $(hostname) (job ${SLURM_ARRAY_JOB_ID:-?})"
  exec "$vodoe" sweep "$scenario" --out "$dir" --shard "$SLURM_ARRAY_TASK_ID/$count" --resume --threads "$threads" "$@"
else
  # Of the sweep options only --no-report applies to the merge.
  merge_options=()
  for option in "$@"; do [ "$option" = "--no-report" ] && merge_options+=(--no-report); done
  echo "vodoe merge of the sweep in $dir into $merged on $(hostname) (job ${SLURM_JOB_ID:-?})"
  exec "$vodoe" merge "$dir" --out "$merged" "${merge_options[@]}"
fi
