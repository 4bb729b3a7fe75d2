#!/usr/bin/env bash
# A campaign on a Slurm cluster: one shard per array task, then a merge job that waits for them.
#
#   CAMPAIGN_OUT=/shared/campaigns/c1 CAMPAIGN_ARGS="--runs 400 --randomize --seed 30000" \
#     sbatch --array=1-20 scripts/slurm/campaign.sbatch
#
# Task K of the array 1-N flies shard K/N into $CAMPAIGN_OUT/shard-K (with --jobs set to the task's
# CPUs); the first task to start submits the merge (afterok on the whole array), which writes
# $CAMPAIGN_OUT/merged. A task that is requeued goes on with the missions its shard had finished
# (campaign --resume). CAMPAIGN_OUT must be on a file system every node sees; INTERCEPTOR names
# the binary (default: interceptor on the PATH).
#SBATCH --job-name=interceptor-campaign
#SBATCH --cpus-per-task=1
#SBATCH --requeue
set -euo pipefail
: "${CAMPAIGN_OUT:?set CAMPAIGN_OUT to the campaign folder}"
BIN=${INTERCEPTOR:-interceptor}

if [ -n "${CAMPAIGN_MERGE_OF:-}" ]; then
  shards=()
  for k in $(seq 1 "$CAMPAIGN_MERGE_OF"); do shards+=("$CAMPAIGN_OUT/shard-$k"); done
  exec "$BIN" campaign merge "${shards[@]}" --out "$CAMPAIGN_OUT/merged"
fi

: "${SLURM_ARRAY_TASK_ID:?submit as an array: sbatch --array=1-N}"
K=$SLURM_ARRAY_TASK_ID
N=$SLURM_ARRAY_TASK_COUNT
if [ "$SLURM_ARRAY_TASK_MIN" -ne 1 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne "$N" ]; then
  echo "campaign.sbatch: the array must be 1-N without gaps (got $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX, $N tasks)" >&2
  exit 2
fi
mkdir -p "$CAMPAIGN_OUT"

# The merge, submitted once: by the task that creates its marker first.
if mkdir "$CAMPAIGN_OUT/.merge-submitted" 2>/dev/null; then
  sbatch --parsable --job-name=interceptor-campaign-merge --dependency="afterok:$SLURM_ARRAY_JOB_ID" \
    --export="ALL,CAMPAIGN_MERGE_OF=$N" --output="$CAMPAIGN_OUT/merge-%j.out" "$0" > "$CAMPAIGN_OUT/.merge-submitted/job"
fi

shard="$CAMPAIGN_OUT/shard-$K"
jobs=${SLURM_CPUS_PER_TASK:-1}
if [ -f "$shard/.campaign-options.json" ] && [ ! -f "$shard/campaign.json" ]; then
  exec "$BIN" campaign --resume "$shard" --jobs "$jobs"
fi
# shellcheck disable=SC2086 # CAMPAIGN_ARGS is a list of options
exec "$BIN" campaign ${CAMPAIGN_ARGS:-} --shard "$K/$N" --jobs "$jobs" --out "$shard"
