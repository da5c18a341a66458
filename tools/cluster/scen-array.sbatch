#!/bin/bash
# One shard of `qrrt scen` per Slurm array task. docs/cli.md shows this file, and
# host-harness/tests/cluster.rs runs it on a single-node Slurm it starts itself:
#   sbatch --array=1-N tools/cluster/scen-array.sbatch OUT SCEN [qrrt scen options...]
#   sbatch --dependency=afterok:JOBID --kill-on-invalid-dep=yes --wrap "qrrt merge OUT/shard-* --out OUT/merged"
# QRRT names the binary (default: qrrt on the PATH).
#SBATCH --job-name=qrrt-scen
#SBATCH --cpus-per-task=1
set -euo pipefail
out="$1"
shift
"${QRRT:-qrrt}" scen "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --out "$out/shard-${SLURM_ARRAY_TASK_ID}"
