#!/usr/bin/env bash
# Bounded memory on the building-scale synthetic sequence (docs/records/map_storage.md): the same run with every
# sub-map kept in memory (map_memory.compact: false), with the default budget, and with a small budget that
# makes sub-maps go to disk. Prints, for each: fps (1000 / the mean ms per frame), peak RSS, sub-map memory
# at the end, ATE, the sub-maps' final states, then the largest difference between each bounded run's trajectory and the
# all-in-memory one's, peak RSS against frames processed and the resident set's range after the first tenth
# (from timing.csv). Several minutes per run.
#   scripts/bench_memory.sh [BUILD] [FRAMES]
set -euo pipefail
build=${1:-build}
frames=${2:-5000}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
out=out/bench/memory
[[ -x "$fdslam" ]] || { echo "bench_memory: $fdslam not found (make build first)" >&2; exit 1; }
mkdir -p "$out"
seq=$out/building_$frames
if [[ ! -f $seq/groundtruth.txt ]]; then
  echo "== fdslam synth --scene building --frames $frames (rendering takes ~1/7 s a frame)"
  "$fdslam" synth "$seq" --scene building --frames "$frames" > /dev/null
fi
printf 'pipeline:\n  map_memory:\n    compact: false\n' > "$out/all_in_memory.yaml"
printf 'pipeline:\n  map_memory:\n    budget_mb: 512\n' > "$out/budget_512.yaml"

runs=(all_in_memory default budget_512)
for r in "${runs[@]}"; do
  config=()
  [[ -f $out/$r.yaml ]] && config=(-c "$out/$r.yaml")
  echo "== $r"
  # --max-map-memory 20: all sub-maps in memory may pass the default limit (a quarter of the memory).
  run_fdslam "${config[@]}" run "$seq" --out "$out/$r" --no-mesh --max-map-memory 20 > /dev/null 2>&1
done

echo "| run | frames | fps | peak RSS (MB) | sub-maps | in memory at the end (MB) | resident / compact / on disk | spills | ATE (m) |"
echo "|---|---|---|---|---|---|---|---|---|"
for r in "${runs[@]}"; do
  s=$out/$r/stats.json
  printf '| %s | %s | %.1f | %.0f | %s | %.0f | %s / %s / %s | %s | %.4f |\n' "$r" "$(stats_field frames "$s")" \
    "$(stats_field fps "$s")" "$(stats_field peak_rss_mb_before_evaluation "$s")" "$(stats_field submaps "$s")" \
    "$(stats_field map_memory_mb "$s")" "$(stats_field resident_submaps "$s")" "$(stats_field compact_submaps "$s")" \
    "$(stats_field on_disk_submaps "$s")" "$(stats_field spills "$s")" "$(stats_field ate_rmse "$s")"
done

echo
echo "largest position difference to the all-in-memory trajectory (same timestamps):"
for r in default budget_512; do
  awk -v name="$r" 'NR == FNR { if ($1 !~ /^#/) p[$1] = $2 " " $3 " " $4; next }
    $1 !~ /^#/ && ($1 in p) { split(p[$1], a, " "); d = sqrt(($2-a[1])^2 + ($3-a[2])^2 + ($4-a[3])^2); n++;
      if (d > m) m = d }
    END { printf "  %s: %.3g m over %d frames\n", name, m, n }' \
    "$out/all_in_memory/trajectory.txt" "$out/$r/trajectory.txt"
done

echo
echo "peak RSS (MB) against frames processed:"
printf '  %-8s' frames; for r in "${runs[@]}"; do printf ' %14s' "$r"; done; echo
step=$(( frames / 10 ))
for ((f = step; f <= frames; f += step)); do
  printf '  %-8s' "$f"
  for r in "${runs[@]}"; do
    # timing.csv: a header, then one row per frame.
    v=$(awk -F, -v row="$f" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "peak_rss_mb") c = i }
      NR == row + 1 && c { print $c }' "$out/$r/timing.csv")
    printf ' %14s' "${v:--}"
  done
  echo
done

echo
echo "resident set after each frame (MB; timing.csv rss_mb) from frame $step on: the spikes over it are transient"
for r in "${runs[@]}"; do
  awk -F, -v name="$r" -v from="$step" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "rss_mb") c = i; next }
    c && $1 >= from { v = $c; if (n == 0 || v < lo) lo = v; if (v > hi) hi = v; s += v; ++n }
    END { if (n) printf "  %-14s min %.0f  mean %.0f  max %.0f\n", name, lo, s / n, hi;
          else printf "  %-14s - (no rss_mb column)\n", name }' "$out/$r/timing.csv"
done
