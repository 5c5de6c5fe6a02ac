#!/usr/bin/env bash
# How well tessera's walls fill thin parts, against PrusaSlicer (classic
# and Arachne perimeters, no skirt) and CuraEngine on the same STL files in
# the same run, tessera's G-code with arcs off and on: over-fill,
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
. bench/cura-definitions.sh
# tessera's G-code of $stl, measured as "$name | tessera $1"; its options
# after
ours() {
  local label=$1 out="$work/$name-${1//[ ,]/-}.gcode"
  shift
  "$tessera" slice "$stl" "$@" --adhesion-height 0.2 --fabric-thickness 0 -o "$out" >/dev/null
  "$measure" --gcode "$out" --mesh "$stl" --skip 2 --name "$name | tessera $label" | sed 's/| G-code //'
}
# PrusaSlicer's G-code of $stl with the perimeter generator $1, measured as
# "$name | PrusaSlicer $1$2"; its options after
prusa() {
  local gen=$1 label="PrusaSlicer $1$2" out="$work/$name-prusa-$1${2//[ ,]/-}.gcode"
  shift 2
  if prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
    --perimeter-generator "$gen" --skirts 0 --center 110,110 "$@" -o "$out" "$stl" >/dev/null 2>&1; then
    "$measure" --gcode "$out" --mesh "$stl" --skip 1 --name "$name | $label" | sed 's/| G-code //'
  else
    echo "| $name | $label failed | | | | | |"
  fi
}
for stl in "$work"/*.stl; do
  name=$(basename "$stl" .stl)
  for walls in variable classic; do
    ours "$walls" --walls "$walls"
  done
  ours "variable, arcs" --arcs
  if command -v prusa-slicer >/dev/null; then
    for gen in classic arachne; do
      prusa "$gen" ""
    done
  fi
  if command -v CuraEngine >/dev/null && [ -n "$def" ]; then
    # (run alone, it fills every layer of the default pattern solid: all its
    # moves there are skin, with or without -s top_layers=4 -s
    # bottom_layers=4 before or after -e0 or -l; so its voids there are
    # not those of the others' two sparse layers)
    if CuraEngine slice -j "$def/fdmprinter.def.json" -s layer_height=0.2 -s layer_height_0=0.2 \
      -s machine_width=220 -s machine_depth=220 -s machine_height=200 -s machine_center_is_zero=false \
      -s adhesion_type=none -e0 -s material_diameter=1.75 -l "$stl" -o "$work/$name-cura.gcode" >/dev/null 2>&1; then
      "$measure" --gcode "$work/$name-cura.gcode" --mesh "$stl" --skip 1 \
        --name "$name | CuraEngine" | sed 's/| G-code //'
    else
      echo "| $name | CuraEngine failed | | | | | |"
    fi
  fi
  # CuraEngine fills every layer of the default solid; so that the default
  # is also compared like for like, tessera and PrusaSlicer fill it solid
  # too (the rows marked "solid")
  if [ "$name" = default ]; then
    ours "variable, solid" --density 100
    if command -v prusa-slicer >/dev/null; then
      for gen in classic arachne; do
        prusa "$gen" ", solid" --fill-density 100% --fill-pattern rectilinear
      done
    fi
  fi
done
{ command -v CuraEngine >/dev/null && [ -n "$def" ]; } || echo "CuraEngine: not installed, or no fdmprinter.def.json (apt-get install cura-engine)"
command -v prusa-slicer >/dev/null || echo "PrusaSlicer: not installed (apt-get install prusa-slicer)"
