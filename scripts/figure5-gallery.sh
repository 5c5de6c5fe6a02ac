#!/usr/bin/env bash
# The paper's Figure 5 rebuilt as galleries from the fixtures, one per
# panel: (a) the unit count, (b) the rotation, (c) the primitive. Each is
# a sweep of the panel's middle fixture; its CSV is written beside it.
#
#   scripts/figure5-gallery.sh [OUT_DIR] [png|svg]      (default: docs, png)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs} ext=${2:-png}
tessera=${TESSERA:-tessera}
mkdir -p "$out"
sweep() {
  local panel=$1 fixture=$2
  shift 2
  "$tessera" sweep "fixtures/$fixture.toml" "$@" --force \
    -o "$out/figure5-$panel.csv" --gallery "$out/figure5-$panel.$ext"
}
sweep a fig5a-units-8 --set repeat.count=6,8,10
sweep b fig5b-rotate-36 --set repeat.angle=7,36,48,72,82
sweep c fig5c-square --set primitive.shape=square,hexagon,triangle
