#!/usr/bin/env bash
# One shard of a `lacs sweep` per job-array task, then one merge: Slurm (or PBS) does the
# scheduling, lacs only computes the points `index % COUNT == ID` and merges the shard
# directories into results byte-identical to an unsharded sweep. See docs/cluster.md.
#
#   jid=$(sbatch --parsable --array=0-7 examples/slurm/sweep.sh)
#   sbatch --dependency=afterok:$jid examples/slurm/sweep.sh merge
#
#SBATCH --job-name=lacs-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=lacs-sweep-%A_%a.log
set -euo pipefail

LACS=${LACS:-lacs}                       # the lacs binary (cargo build --release: target/release/lacs)
SCENARIO=${SCENARIO:-ch4-3d}             # preset name or scenario file
OUT=${OUT:-out/sweep-array}              # one shard-<i> directory per task, merged/ at the end
# the grid and metric, as `lacs sweep` takes them (word-split on purpose)
SWEEP_ARGS=${SWEEP_ARGS:---param gamma=1e3..1e6:log:8 --param bandwidth=10,20,40 --metric critical-delay --bound 100 --max-delay 0.2}

if [ "${1:-}" = merge ]; then
    shopt -s nullglob
    shards=("$OUT"/shard-*)
    [ ${#shards[@]} -gt 0 ] || { echo "no shard directories in $OUT" >&2; exit 2; }
    exec "$LACS" sweep merge "$OUT/merged" "${shards[@]}"
fi

# Slurm sets SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (use --array=0-(n-1));
# under PBS Pro set ARRAY_COUNT yourself (qsub -J 0-7 -v ARRAY_COUNT=8), PBS_ARRAY_INDEX is set.
ID=${SLURM_ARRAY_TASK_ID:-${PBS_ARRAY_INDEX:-}}
COUNT=${SLURM_ARRAY_TASK_COUNT:-${ARRAY_COUNT:-}}
if [ -z "$ID" ] || [ -z "$COUNT" ]; then
    echo "not inside a job array: set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT" >&2
    exit 2
fi
# the sweep's threads: the CPUs the scheduler gave this task
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${NCPUS:-${RAYON_NUM_THREADS:-}}}
[ -n "$RAYON_NUM_THREADS" ] || unset RAYON_NUM_THREADS

# shellcheck disable=SC2086
"$LACS" sweep "$SCENARIO" $SWEEP_ARGS --shard "$ID/$COUNT" --out "$OUT/shard-$ID" --resume --quiet
