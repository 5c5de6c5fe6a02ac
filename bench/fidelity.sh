#!/usr/bin/env bash
# How well tessera's walls fill thin parts, against PrusaSlicer (classic
# perimeters, no skirt) on the same STL files in the same run: over-fill,
# voids, beads outside the part and the volume ratio of the layers above
# the first (tessera's: above the layer onto the fabric, which is fed more
# on purpose). Every G-code, tessera's included, is measured the same way
# (examples/fidelity.rs): each move's width from its E, against the mesh's
# section at the layer's mid-height.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
cargo build --release --quiet --example fidelity
tessera=target/release/tessera
measure=target/release/examples/fidelity
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "tessera's plan, variable and classic walls (layers from the second):"
"$measure" --stl "$work"
echo
echo "the G-code of each slicer, measured alike:"
echo "| mesh | slicer | over-fill | voids | outside | volume | |"
echo "|---|---|---|---|---|---|---|"
for stl in "$work"/*.stl; do
  name=$(basename "$stl" .stl)
  for walls in variable classic; do
    "$tessera" slice "$stl" --walls "$walls" --adhesion-height 0.2 --fabric-thickness 0 \
      -o "$work/$name-$walls.gcode" >/dev/null
    "$measure" --gcode "$work/$name-$walls.gcode" --mesh "$stl" --skip 2 \
      --name "$name | tessera $walls" | sed 's/| G-code //'
  done
  if command -v prusa-slicer >/dev/null; then
    prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
      --perimeter-generator classic --skirts 0 --center 110,110 \
      -o "$work/$name-prusa.gcode" "$stl" >/dev/null 2>&1 || { echo "| $name | PrusaSlicer failed | | | | | |"; continue; }
    "$measure" --gcode "$work/$name-prusa.gcode" --mesh "$stl" --skip 1 \
      --name "$name | PrusaSlicer classic" | sed 's/| G-code //'
  fi
done
command -v prusa-slicer >/dev/null || echo "PrusaSlicer: not installed (apt-get install prusa-slicer)"
