#!/usr/bin/env bash
# tessera's slicer against PrusaSlicer (classic perimeters) and CuraEngine
# on the same STL in the same run: the 4 x 4 swirl speed fixture at 0.2 mm.
# Prints each time and the ratios, and the time of the swirl on an 8 x 8
# layout against the 4 x 4 (the growth with the tile count). With
# openscad installed, the same two slicers also take the swirl as
# OpenSCAD writes it (bench/swirl.scad: an ASCII STL of CGAL's union,
# about two minutes to render), where PrusaSlicer is relatively faster. Peers that
# are not installed are skipped with a hint (Debian: apt-get install prusa-slicer cura-engine;
# CuraEngine also needs Cura's printer definitions, fdmprinter.def.json:
# from CURA_DEFINITIONS, an installed cura package, or the cura package
# unpacked by this script into ~/.cache/tessera/cura).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
tessera=target/release/tessera
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$tessera" render fixtures/swirl-4x4.toml -o "$work/swirl.stl" 2>/dev/null
# the same swirl on an 8 x 8 layout, for the growth: 4 times the tiles
sed 's/count = \[4, 4\]/count = [8, 8]/' fixtures/swirl-4x4.toml >"$work/swirl-8x8.toml"
"$tessera" render "$work/swirl-8x8.toml" -o "$work/swirl-8x8.stl" 2>/dev/null

ms() { local s; s=$(date +%s%N); "$@" >"$work/log" 2>&1 || { echo "failed: $*" >&2; tail -5 "$work/log" >&2; return 1; }; echo $(( ($(date +%s%N) - s) / 1000000 )); }

# tessera takes well under a second, where one run is noisy: the median
# of seven after one to warm the caches (PrusaSlicer's of three;
# CuraEngine, the slowest, runs once)
"$tessera" slice "$work/swirl.stl" --material pla -o "$work/tessera.gcode" >/dev/null
runs=()
for _ in 1 2 3 4 5 6 7; do
  runs+=("$(ms "$tessera" slice "$work/swirl.stl" --material pla -o "$work/tessera.gcode")")
done
t=$(printf '%s\n' "${runs[@]}" | sort -n | sed -n 4p)
echo "tessera slice           ${t} ms   (median of ${runs[*]} ms)"
runs8=()
for _ in 1 2 3 4 5; do
  runs8+=("$(ms "$tessera" slice "$work/swirl-8x8.stl" --material pla -o "$work/tessera-8x8.gcode")")
done
t8=$(printf '%s\n' "${runs8[@]}" | sort -n | sed -n 3p)
echo "tessera slice, 8 x 8    ${t8} ms   (median of ${runs8[*]} ms)   $(awk -v a="$t8" -v b="$t" 'BEGIN { printf "%.1f", a / (b > 0 ? b : 1) }')x the 4 x 4 for 4x the tiles (target: at most 4.5x)"
if command -v prusa-slicer >/dev/null; then
  # the peer's median of three, as noisy a machine slows it too
  pruns=()
  for _ in 1 2 3; do
    pruns+=("$(ms prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
        --perimeter-generator classic -o "$work/prusa.gcode" "$work/swirl.stl")")
  done
  p=$(printf '%s\n' "${pruns[@]}" | sort -n | sed -n 2p)
  echo "PrusaSlicer (classic)   ${p} ms   (median of ${pruns[*]} ms)   tessera is $(( p / (t > 0 ? t : 1) ))x faster (target: 100x)"
  if command -v openscad >/dev/null && openscad -o "$work/swirl-openscad.stl" bench/swirl.scad >/dev/null 2>&1; then
    # the two taking turns, so that both see the same machine
    oruns=(); opruns=()
    "$tessera" slice "$work/swirl-openscad.stl" --material pla -o "$work/tessera-o.gcode" >/dev/null
    for _ in 1 2 3; do
      for _ in 1 2 3; do
        oruns+=("$(ms "$tessera" slice "$work/swirl-openscad.stl" --material pla -o "$work/tessera-o.gcode")")
      done
      opruns+=("$(ms prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
          --perimeter-generator classic -o "$work/prusa-o.gcode" "$work/swirl-openscad.stl")")
    done
    ot=$(printf '%s\n' "${oruns[@]}" | sort -n | sed -n 5p)
    op=$(printf '%s\n' "${opruns[@]}" | sort -n | sed -n 2p)
    echo "OpenSCAD's swirl STL:   tessera ${ot} ms (median of ${oruns[*]}), PrusaSlicer ${op} ms (median of ${opruns[*]})   tessera is $(( op / (ot > 0 ? ot : 1) ))x faster (target: 100x)"
  else
    echo "OpenSCAD's swirl STL: skipped (apt-get install openscad)"
  fi
else
  echo "PrusaSlicer: not installed (apt-get install prusa-slicer)"
fi
. bench/cura-definitions.sh
if command -v CuraEngine >/dev/null && [ -n "$def" ] && [ -f "$def/fdmprinter.def.json" ]; then
  c=$(ms CuraEngine slice -j "$def/fdmprinter.def.json" -s layer_height=0.2 \
      -s machine_width=250 -s machine_depth=250 -s machine_height=200 \
      -l "$work/swirl.stl" -o "$work/cura.gcode")
  echo "CuraEngine              ${c} ms   tessera is $(( c / (t > 0 ? t : 1) ))x faster"
else
  echo "CuraEngine: not installed, or no fdmprinter.def.json (apt-get install cura-engine; the script unpacks the cura package's definitions itself, or set CURA_DEFINITIONS)"
fi
