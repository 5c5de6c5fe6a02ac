#!/usr/bin/env bash
# A sweep cut into N shards run by GNU parallel, here or over ssh, then
# merged into the CSV the unsharded sweep writes.
#
#   scripts/sweep-parallel.sh N OUT.csv PATTERN --set KEY=VALUES...
#
# SSHLOGIN="4/alice@box1,4/box2,:" spreads the shards over those hosts
# (":" is this machine), each needing tessera on its PATH; the pattern
# goes to each host and its CSV comes back. TESSERA names the binary.
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 N OUT.csv PATTERN --set KEY=VALUES..." >&2; exit 2; }
n=$1 out=$2 pattern=$3
shift 3
tessera=${TESSERA:-tessera}
parts=$(mktemp -d "${out%.csv}.parts.XXXXXX")
# shards that share a machine share its cores
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}
if [ -n "${SSHLOGIN:-}" ]; then
  # the remote side works in its home folder: the pattern by name, its
  # CSV returned beside it here
  cd "$(dirname "$pattern")"
  base=$(basename "$pattern") tag=$(basename "$parts")
  seq 1 "$n" | parallel --halt now,fail=1 --sshlogin "$SSHLOGIN" \
    --env RAYON_NUM_THREADS --basefile "$base" \
    --return "$tag-{}.csv" --cleanup -q \
    "$tessera" sweep "$base" "$@" --shard "{}/$n" -o "$tag-{}.csv"
  cd - >/dev/null
  for k in $(seq 1 "$n"); do
    mv "$(dirname "$pattern")/$tag-$k.csv" "$parts/part-$k.csv"
  done
else
  seq 1 "$n" | parallel --halt now,fail=1 -q \
    "$tessera" sweep "$pattern" "$@" --shard "{}/$n" -o "$parts/part-{}.csv"
fi
"$tessera" sweep --merge "$parts"/part-*.csv -o "$out"
rm -r "$parts"
