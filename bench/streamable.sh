#!/usr/bin/env bash
# How streamable each slicer's G-code is, on the fidelity bench's meshes
# (examples/fidelity.rs --stl) and the OpenSCAD swirl (bench/swirl.scad),
# in one run: tessera (arcs off and on), PrusaSlicer 2.5 classic and
# Arachne, and CuraEngine, each with its own defaults at 0.2 mm layers.
# Every file is read by bench/gcode_stats.py, not by tessera: bytes,
# lines, moves, the share of extrusions under 0.1 mm, moves under 2 ms,
# the most moves asked for in any 1 s (each at its own F), z hops,
# travels and their length, and arcs. Then tessera's arcs-off figures
# against the targets, per mesh.
#
#   bench/streamable.sh            # every mesh
#   STREAMABLE_MESHES="default swirl-4x4" bench/streamable.sh
#
# Peers that are not installed are left out with a hint (Debian: apt-get
# install prusa-slicer cura-engine; Cura's definitions as bench/slicers.sh
# finds them). OpenSCAD renders the swirl when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
cargo build --release --quiet --example fidelity
tessera=target/release/tessera
stats="python3 bench/gcode_stats.py"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
target/release/examples/fidelity --stl "$work" >/dev/null
if command -v openscad >/dev/null && { [ -z "${STREAMABLE_MESHES:-}" ] || grep -qw swirl-openscad <<<"$STREAMABLE_MESHES"; }; then
  openscad -o "$work/swirl-openscad.stl" bench/swirl.scad >/dev/null 2>&1 || echo "openscad failed on bench/swirl.scad"
fi
. bench/cura-definitions.sh

echo "| mesh | slicer | bytes | lines | moves | extrusions < 0.1 mm | moves < 2 ms | peak moves in 1 s | hops | travels | travel | of it, to the pause | arcs |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for stl in "$work"/*.stl; do
  name=$(basename "$stl" .stl)
  if [ -n "${STREAMABLE_MESHES:-}" ] && ! grep -qw "$name" <<<"$STREAMABLE_MESHES"; then
    continue
  fi
  mkdir -p "$work/$name"
  g="$work/$name"
  # tessera with the fidelity bench's settings (no fabric, so that the
  # peers print the same part), arcs off and on
  if ! "$tessera" slice "$stl" --adhesion-height 0.2 --fabric-thickness 0 -o "$g/tessera.gcode" >"$g/log" 2>&1; then
    echo "| $name | tessera refused it: $(head -1 "$g/log" | cut -c1-160) | | | | | | | | | | | |"
    rm -rf "$g"
    continue
  fi
  "$tessera" slice "$stl" --adhesion-height 0.2 --fabric-thickness 0 --arcs -o "$g/tessera-arcs.gcode" >/dev/null
  peers=()
  if command -v prusa-slicer >/dev/null; then
    for gen in classic arachne; do
      prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
        --perimeter-generator "$gen" --skirts 0 --center 110,110 \
        -o "$g/prusaslicer-$gen.gcode" "$stl" >/dev/null 2>&1 && peers+=("$g/prusaslicer-$gen.gcode")
    done
  fi
  if command -v CuraEngine >/dev/null && [ -n "$def" ]; then
    # (run alone, it fills every layer of the default pattern solid: all its
    # moves there are skin, with or without -s top_layers=4 -s
    # bottom_layers=4 before or after -e0 or -l; so its voids there are
    # not those of the others' two sparse layers)
    CuraEngine slice -j "$def/fdmprinter.def.json" -s layer_height=0.2 -s layer_height_0=0.2 \
      -s machine_width=220 -s machine_depth=220 -s machine_height=200 -s machine_center_is_zero=false \
      -s adhesion_type=none -e0 -s material_diameter=1.75 -l "$stl" -o "$g/curaengine.gcode" >/dev/null 2>&1 && peers+=("$g/curaengine.gcode")
  fi
  $stats "$name" "$g/tessera.gcode" "$g/tessera-arcs.gcode" "${peers[@]}"
done
command -v prusa-slicer >/dev/null || echo "PrusaSlicer: not installed (apt-get install prusa-slicer)"
{ command -v CuraEngine >/dev/null && [ -n "$def" ]; } || echo "CuraEngine: not installed, or no fdmprinter.def.json (apt-get install cura-engine)"

echo
echo "tessera (arcs off) against the targets: file no larger than PrusaSlicer classic's, at most 2 % of"
echo "extrusions under 0.1 mm, at most 150 moves in any 1 s, hops at most a tenth of the travels,"
echo "travel, without the trip to the park position for the pause and back (the peers do not"
echo "pause), at most PrusaSlicer classic's x 1.05; and arcs on, on the default, at least 25 %"
echo "fewer lines than off:"
for d in "$work"/*/; do
  name=$(basename "$d")
  [ -f "$d/tessera.gcode" ] || continue
  python3 - "$name" "$d" <<'PY'
import sys, importlib.util, os
spec = importlib.util.spec_from_file_location("gs", "bench/gcode_stats.py")
gs = importlib.util.module_from_spec(spec); spec.loader.exec_module(gs)
name, d = sys.argv[1], sys.argv[2]
t = gs.stats(os.path.join(d, "tessera.gcode"))
a = gs.stats(os.path.join(d, "tessera-arcs.gcode"))
p = os.path.join(d, "prusaslicer-classic.gcode")
p = gs.stats(p) if os.path.exists(p) else None
checks = [
    ("size", p is None or t["bytes"] <= p["bytes"], f"{t['bytes']/1e6:.2f} MB" + (f" vs {p['bytes']/1e6:.2f}" if p else "")),
    ("short", t["short"] <= 2.0, f"{t['short']:.1f} %"),
    ("peak", t["peak"] <= 150, f"{t['peak']}"),
    ("hops", t["hops"] <= t["travels"] / 10, f"{t['hops']} of {t['travels']}"),
    ("travel", p is None or t["travel_m"] - t["pause_m"] <= p["travel_m"] * 1.05, f"{t['travel_m'] - t['pause_m']:.2f} m" + (f" vs {p['travel_m']:.2f}" if p else "")),
]
cut = 100.0 * (1 - a["lines"] / max(t["lines"], 1))
if name == "default":
    checks.append(("arcs", cut >= 25.0, f"{cut:.0f} % fewer lines"))
else:
    checks.append(("arcs", True, f"{cut:.0f} % fewer lines, no target"))
print(f"{name}: " + ", ".join(f"{k} {'ok' if ok else 'MISSED'} ({v})" for k, ok, v in checks))
PY
done
