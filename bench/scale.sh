#!/usr/bin/env bash
# Garment scale: fixtures/swirl-4x4.toml grown to n × n tiles on an
# n·30 mm square fabric (no tile clipped), sliced on the 1 m Klipper
# profile (profiles/printers/large-format-klipper.toml), in one run:
# wall time, peak memory (getrusage's maximum resident set, through GNU
# time), G-code size, and each size's time and memory against the one
# before (4× the tiles); then PrusaSlicer 2.5 classic beside tessera on
# the 8 × 8 STL, and the report's cost on the default pattern.
#
#   bench/scale.sh              # 8 × 8, 16 × 16 and 32 × 32
#   SCALE_SIZES="8 16" bench/scale.sh
#   SCALE_PRUSA=0 bench/scale.sh  # without PrusaSlicer (a minute)
#   SCALE_RUNS=5 bench/scale.sh   # each of tessera's slices five times
#
# Each of tessera's slices runs SCALE_RUNS times (3 unless told), turn
# about with the other sizes, and the table gives the median wall time
# and the largest peak memory, so that one slow moment of a shared
# machine does not decide a ratio; every run's wall time is listed
# under the table.
#
# Targets: 32 × 32 in at most 5 s and 500 MB; each 4× of tiles at most
# 4.5× the time; --report at most half the slice's time on the default.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
tessera="$PWD/target/release/tessera"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v /usr/bin/time >/dev/null || { echo "needs GNU time (apt-get install time)"; exit 1; }

# wall seconds and peak MB of a command, as "secs mb"
measure() {
  /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; return 1; }
  awk '{printf "%.2f %.0f\n", $1, $2 / 1024}' "$work/time"
}

# median of the numbers on stdin
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

sizes=(${SCALE_SIZES:-8 16 32})
for n in "${sizes[@]}"; do
  sed "s/count = \[4, 4\]/count = [$n, $n]/; s/size = \[180.0, 180.0\]/size = [$((n * 30)).0, $((n * 30)).0]/" \
    fixtures/swirl-4x4.toml >"$work/swirl-$n.toml"
  : >"$work/runs-$n"
done
# the sizes turn about, run by run
for ((r = 0; r < ${SCALE_RUNS:-3}; r++)); do
  for n in "${sizes[@]}"; do
    measure "$tessera" slice "$work/swirl-$n.toml" --printer large-format-klipper -o "$work/swirl-$n.gcode" >>"$work/runs-$n"
    stat -c %s "$work/swirl-$n.gcode" >"$work/size-$n"
    rm -f "$work/swirl-$n.gcode"
  done
done

echo "| layout | fabric | tiles | slice (wall, median) | peak memory (most) | G-code | time × | memory × |"
echo "|---|---|---|---|---|---|---|---|"
prev_t=""; prev_m=""
for n in "${sizes[@]}"; do
  t=$(awk '{ print $1 }' "$work/runs-$n" | median)
  m=$(awk '{ print $2 }' "$work/runs-$n" | sort -g | tail -1)
  size=$(cat "$work/size-$n")
  gt="" ; gm=""
  if [ -n "$prev_t" ]; then
    gt=$(awk -v a="$t" -v b="$prev_t" 'BEGIN { printf "%.1f", a / b }')
    gm=$(awk -v a="$m" -v b="$prev_m" 'BEGIN { printf "%.1f", a / b }')
  fi
  printf "| %d × %d | %d mm | %d | %.2f s | %s MB | %.0f MB | %s | %s |\n" \
    "$n" "$n" $((n * 30)) $((n * n)) "$t" "$m" "$(awk -v s="$size" 'BEGIN { print s / 1e6 }')" "$gt" "$gm"
  prev_t=$t; prev_m=$m
done
for n in "${sizes[@]}"; do
  echo "$n × $n, each run: $(awk '{ printf "%s s  ", $1 }' "$work/runs-$n")"
done

echo
if [ "${SCALE_PRUSA:-1}" != 0 ] && command -v prusa-slicer >/dev/null; then
  f="$work/swirl-8.toml"
  [ -f "$f" ] || sed "s/count = \[4, 4\]/count = [8, 8]/; s/size = \[180.0, 180.0\]/size = [240.0, 240.0]/" fixtures/swirl-4x4.toml >"$f"
  "$tessera" render "$f" -o "$work/swirl-8.stl" >/dev/null
  read -r tt tm < <(measure "$tessera" slice "$work/swirl-8.stl" --printer large-format-klipper -o "$work/t.gcode")
  read -r pt pm < <(measure prusa-slicer --export-gcode --layer-height 0.2 --first-layer-height 0.2 \
    --skirts 0 --bed-shape 0x0,1000x0,1000x1000,0x1000 --center 500,500 -o "$work/p.gcode" "$work/swirl-8.stl")
  echo "8 × 8 STL: tessera $tt s, $tm MB; PrusaSlicer 2.5 classic $pt s, $pm MB: $(awk -v a="$pt" -v b="$tt" 'BEGIN { printf "%.0f", a / b }')× faster"
else
  echo "PrusaSlicer: left out (not installed, or SCALE_PRUSA=0)"
fi

# the default's slice takes a tenth of a second, where one run of each
# is mostly noise: seven of each, turn about, timed to the millisecond,
# and their medians
ms() {
  local s; s=$(date +%s%N)
  "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; return 1; }
  echo $((($(date +%s%N) - s) / 1000000))
}
: >"$work/plain"; : >"$work/report"
for _ in 1 2 3 4 5 6 7; do
  ms "$tessera" slice fixtures/default.toml -o "$work/d.gcode" >>"$work/plain"
  ms "$tessera" slice fixtures/default.toml --report -o "$work/r.gcode" >>"$work/report"
done
st=$(median <"$work/plain"); rt=$(median <"$work/report")
echo "default pattern: slice $st ms, with --report $rt ms (medians of 7, turn about; the report adds $(awk -v a="$rt" -v b="$st" 'BEGIN { printf "%.0f", (a - b) / b * 100 }') % of the slice)"
echo "  each run: slice $(tr '\n' ' ' <"$work/plain")ms; with --report $(tr '\n' ' ' <"$work/report")ms"
