#!/usr/bin/env bash
# Shows that a change of code leaves every output alone: builds BASE (a
# commit, default main) and the working tree, runs both binaries on every
# fixture and compares the G-code (three printers), STL, OBJ, SCAD and SVG
# files and the text of check, info, preview, layers, sweep and every --help,
# byte for byte.
# The title lines (the version and the source path) are left out.
# Prints one line per difference; exit 1 when any differs.
#
#   scripts/same-outputs.sh [BASE]
#
# The 20 x 20 fixtures are rendered but not sliced (a minute each); set
# SAME_OUTPUTS_ALL=1 to slice them too.
set -euo pipefail
cd "$(dirname "$0")/.."
base="${1:-main}"
root="$PWD"
work="$(mktemp -d)"
trap 'git -C "$root" worktree remove --force "$work/base" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

git worktree add --detach --quiet "$work/base" "$base"
# the base keeps its own target folder between runs, so a second run
# against the same base does not rebuild it
CARGO_TARGET_DIR="${SAME_OUTPUTS_TARGET:-$root/target/same-outputs}" \
  cargo build --release --quiet --manifest-path "$work/base/Cargo.toml"
mkdir -p "$work/bin-base" "$work/bin-head"
cp "${SAME_OUTPUTS_TARGET:-$root/target/same-outputs}/release/tessera" "$work/bin-base/tessera"
cargo build --release --quiet
cp target/release/tessera "$work/bin-head/tessera"

# runs one binary over every fixture into OUT
outputs() {
  local bin="$1" out="$2" f name
  mkdir -p "$out"
  for f in fixtures/*.toml; do
    name="$(basename "$f" .toml)"
    "$bin" export "$f" --format scad -o "$out/$name.scad" >/dev/null 2>&1 || echo "exit $?" >"$out/$name.scad.err"
    "$bin" export "$f" -o "$out/$name.svg" >/dev/null 2>&1 || echo "exit $?" >"$out/$name.svg.err"
    "$bin" render "$f" -o "$out/$name.stl" >"$out/$name.render.txt" 2>&1 || true
    "$bin" render "$f" -o "$out/$name.obj" >/dev/null 2>&1 || true
    "$bin" check "$f" >"$out/$name.check.txt" 2>&1 || echo "exit $?" >>"$out/$name.check.txt"
    "$bin" info "$f" >"$out/$name.info.txt" 2>&1 || echo "exit $?" >>"$out/$name.info.txt"
    "$bin" preview "$f" --ascii >"$out/$name.preview.txt" 2>&1 || echo "exit $?" >>"$out/$name.preview.txt"
    "$bin" preview "$f" --violations --width 60 --height 20 >"$out/$name.marks.txt" 2>&1 || echo "exit $?" >>"$out/$name.marks.txt"
    case "$name" in *20x20*) [ "${SAME_OUTPUTS_ALL:-0}" = 1 ] || continue ;; esac
    for printer in generic-marlin prusa-mk3s klipper; do
      "$bin" slice "$f" --printer "$printer" -o "$out/$name.$printer.gcode" \
        >"$out/$name.$printer.slice.txt" 2>&1 || echo "exit $?" >>"$out/$name.$printer.slice.txt"
    done
  done
  for c in "" preview check export render info crosscheck sweep slice layers profiles fmt edit new; do
    "$bin" $c --help >"$out/help-${c:-tessera}.txt" 2>&1 || echo "exit $?" >>"$out/help-${c:-tessera}.txt"
  done
  "$bin" layers fixtures/swirl-4x4.toml --width 70 --height 30 >"$out/layers.txt" 2>&1 || echo "exit $?" >>"$out/layers.txt"
  "$bin" layers "$out/swirl-4x4.klipper.gcode" --layer 7 --ascii >"$out/layers-gcode.txt" 2>&1 || echo "exit $?" >>"$out/layers-gcode.txt"
  "$bin" slice "$out/swirl-4x4.stl" --walls classic -o "$out/swirl-stl.classic.gcode" >/dev/null 2>&1 || true
  "$bin" sweep fixtures/default.toml --set tiling.gap=1,2 --set repeat.count=6,8 \
    -o "$out/sweep.csv" >/dev/null 2>&1 || echo "exit $?" >"$out/sweep.err"
}

outputs "$work/bin-base/tessera" "$work/base-out" &
outputs "$work/bin-head/tessera" "$work/head-out"
wait

# a file without its title: the first line of G-code and SCAD (the
# version and the path it came from), the 80-byte header of a binary STL; the
# paths of the two output folders, and of the two binaries (which hints and
# notes name), are made alike
body() {
  case "$1" in
    *.stl) tail -c +81 "$1" ;;
    *.gcode | *.scad) tail -n +2 "$1" | sed "s|$work/[a-z-]*out/||g; s|$work/bin-[a-z]*/||g" ;;
    *) sed "s|$work/[a-z-]*out/||g; s|$work/bin-[a-z]*/||g" "$1" ;;
  esac
}

differ=0
for a in "$work"/base-out/*; do
  name="$(basename "$a")"
  b="$work/head-out/$name"
  if [ ! -e "$b" ]; then
    echo "only before: $name"; differ=1; continue
  fi
  if ! cmp -s <(body "$a") <(body "$b"); then
    echo "differs: $name"; differ=1
  fi
done
for b in "$work"/head-out/*; do
  [ -e "$work/base-out/$(basename "$b")" ] || { echo "only after: $(basename "$b")"; differ=1; }
done
n=$(find "$work/base-out" -type f | wc -l)
if [ "$differ" = 0 ]; then
  echo "all $n outputs of $base and the working tree are the same"
else
  exit 1
fi
