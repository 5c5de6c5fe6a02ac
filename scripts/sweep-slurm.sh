#!/usr/bin/env bash
# A sweep cut into N shards, one Slurm array task each, then merged into
# the CSV the unsharded sweep writes. Run it on a login node; OUT.csv's
# folder must be on a filesystem the compute nodes share.
#
#   scripts/sweep-slurm.sh N OUT.csv PATTERN --set KEY=VALUES...
#
# TESSERA names the binary; SBATCH_PARTITION and the other SBATCH_*
# variables choose where the tasks run.
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 N OUT.csv PATTERN --set KEY=VALUES..." >&2; exit 2; }
n=$1 out=$2 pattern=$3
shift 3
tessera=${TESSERA:-tessera}
parts=$(mktemp -d "${out%.csv}.parts.XXXXXX")
cat > "$parts/shard.sh" <<JOB
#!/usr/bin/env bash
set -euo pipefail
exec "$tessera" sweep "\$@" \\
  --shard "\$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT" \\
  -o "$parts/part-\$SLURM_ARRAY_TASK_ID.csv"
JOB
# --wait returns when every task has ended, non-zero if one failed
sbatch --wait --array=1-"$n" --job-name=tessera-sweep \
  --output="$parts/shard-%a.log" "$parts/shard.sh" "$pattern" "$@"
"$tessera" sweep --merge "$parts"/part-*.csv -o "$out"
rm -r "$parts"
