#!/bin/bash
# A Monte Carlo campaign of the planar study on a Slurm cluster: a job array of shards and a
# merge job that starts when every shard has succeeded.
#
# From the repository's root on the login node (the checkout on a file system the compute
# nodes share):
#
#     DRAWS=2000 SHARDS=16 bash examples/slurm/monte_carlo.sbatch
#
# It builds the command line once, brings the controller files up to date once (every shard
# must run the same files: `merge` refuses shards of different configurations), then submits
#   1. the array `--array=0-(SHARDS-1)`: task K runs
#      `xtask evaluate --monte-carlo DRAWS --shard auto --out DIR` (auto: K and the count
#      from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT), which writes
#      DIR/shard-K-of-SHARDS.json (task 0 also the nominal runs' CSV files and plots);
#   2. `xtask merge DIR`, with --dependency=afterok on the array, which checks the shards and
#      writes DIR/report.md, the report a single `evaluate --monte-carlo DRAWS` writes.
# A failed task can be run again alone (`sbatch --array=K examples/slurm/monte_carlo.sbatch`
# with the same DRAWS, SHARDS and OUT exported): it replaces its own shard file.
#
# The #SBATCH lines apply to the array tasks; adapt them (partition, account) to the site.
#SBATCH --job-name=ffsms-monte-carlo
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail

if [ -z "${SLURM_JOB_ID:-}" ]; then
    DRAWS=${DRAWS:-2000}
    SHARDS=${SHARDS:-16}
    OUT=${OUT:-reports/campaign-$(date +%Y%m%d-%H%M%S)}
    cargo build --release --quiet --package xtask
    ./target/release/xtask evaluate --quiet
    array=$(sbatch --parsable --array="0-$((SHARDS - 1))" \
        --export=ALL,DRAWS="$DRAWS",SHARDS="$SHARDS",OUT="$OUT" "$0")
    sbatch --parsable --job-name=ffsms-merge --dependency=afterok:"$array" \
        --output="slurm-%j-merge.out" --wrap "./target/release/xtask merge $OUT --quiet"
    echo "submitted array $array ($SHARDS shards of $DRAWS draws) and its merge into $OUT"
    exit 0
fi

exec ./target/release/xtask evaluate --monte-carlo "$DRAWS" --shard auto --out "$OUT" --quiet
