#!/usr/bin/env bash
# Times tessera against OpenSCAD on the same design in one run and prints
# both times and their ratio. The machine is noisy: compare ratios, not
# absolute times.
#
#   bench/peers.sh            # 2-D layout to SVG, and the 4 × 4 swirl relief to STL
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/tessera
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }
best_of() { # n command...: fastest of n runs, in seconds
  local n=$1; shift; local best=
  for _ in $(seq "$n"); do
    local t0 t1; t0=$(now); "$@" >/dev/null 2>&1; t1=$(now)
    best=$(echo "$t1 - $t0" | bc -l | awk -v b="$best" '{ if (b == "" || $1 < b) print $1; else print b }')
  done
  echo "$best"
}

pattern=fixtures/default-20x20.toml
t_tessera=$(best_of 5 "$bin" export "$pattern" --format svg -o "$tmp/tessera.svg")
printf 'tessera  export svg, 20 × 20 tiles: %8.3f s (best of 5, whole process)\n' "$t_tessera"

if ! command -v openscad >/dev/null 2>&1; then
  echo "openscad not installed: skipping the peer (apt-get install openscad)"
  exit 0
fi
step=$("$bin" info "$pattern" --json | sed -n 's/.*"lattice_step": \[\([0-9.]*\),.*/\1/p; /"lattice_step"/{n;s/^ *\([0-9.]*\),*/\1/p}' | head -1)
t_scad=$(best_of 1 openscad -D "n=20" -D "step=$step" -o "$tmp/openscad.svg" bench/default-2d.scad)
printf 'openscad export svg, 20 × 20 tiles: %8.3f s (%s)\n' "$t_scad" "$(openscad --version 2>&1 | head -1)"
printf 'ratio    openscad / tessera: %.0f×\n' "$(echo "$t_scad / $t_tessera" | bc -l)"

# 3-D: the swirl relief, tessera's extrusion against CGAL's 3-D union
pattern=fixtures/swirl-4x4.toml
t_tessera=$(best_of 5 "$bin" render "$pattern" -o "$tmp/tessera.stl")
printf 'tessera  render stl, 4 × 4 swirl:    %8.3f s (best of 5, whole process)\n' "$t_tessera"
step=$("$bin" info "$pattern" --json | sed -n '/"lattice_step"/{n;s/^ *\([0-9.]*\),*/\1/p}' | head -1)
t_scad=$(best_of 1 openscad -D "n=4" -D "step=$step" -o "$tmp/openscad.stl" bench/swirl.scad)
printf 'openscad render stl, 4 × 4 swirl:    %8.3f s (CGAL union)\n' "$t_scad"
printf 'ratio    openscad / tessera: %.0f×\n' "$(echo "$t_scad / $t_tessera" | bc -l)"
