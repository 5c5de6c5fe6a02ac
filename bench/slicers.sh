#!/usr/bin/env bash
# tessera's slicer against PrusaSlicer (classic perimeters) and CuraEngine
# on the same STL in the same run: the 4 x 4 swirl speed fixture at 0.2 mm.
# Prints each time and the ratios. Peers that are not installed are
# skipped with a hint (Debian: apt-get install prusa-slicer cura-engine;
# CuraEngine also needs Cura's printer definitions, fdmprinter.def.json,
# from the cura package, found through CURA_DEFINITIONS or the usual paths).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
tessera=target/release/tessera
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$tessera" render fixtures/swirl-4x4.toml -o "$work/swirl.stl" 2>/dev/null

ms() { local s; s=$(date +%s%N); "$@" >"$work/log" 2>&1 || { echo "failed: $*" >&2; tail -5 "$work/log" >&2; return 1; }; echo $(( ($(date +%s%N) - s) / 1000000 )); }

t=$(ms "$tessera" slice "$work/swirl.stl" --material pla -o "$work/tessera.gcode")
echo "tessera slice           ${t} ms"
if command -v prusa-slicer >/dev/null; then
  p=$(ms prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
      --perimeter-generator classic -o "$work/prusa.gcode" "$work/swirl.stl")
  echo "PrusaSlicer (classic)   ${p} ms   tessera is $(( p / (t > 0 ? t : 1) ))x faster (target: 50x)"
else
  echo "PrusaSlicer: not installed (apt-get install prusa-slicer)"
fi
def="${CURA_DEFINITIONS:-}"
for d in /usr/share/cura/resources/definitions /usr/share/cura-engine/definitions; do
  [ -z "$def" ] && [ -f "$d/fdmprinter.def.json" ] && def="$d"
done
if command -v CuraEngine >/dev/null && [ -n "$def" ]; then
  c=$(ms CuraEngine slice -j "$def/fdmprinter.def.json" -s layer_height=0.2 \
      -l "$work/swirl.stl" -o "$work/cura.gcode")
  echo "CuraEngine              ${c} ms   tessera is $(( c / (t > 0 ? t : 1) ))x faster"
else
  echo "CuraEngine: not installed, or no fdmprinter.def.json (apt-get install cura-engine cura)"
fi
