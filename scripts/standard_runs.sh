#!/usr/bin/env bash
# The standard runs that a tracker or map default must not make worse (docs/records/tracker.md): RedKitchen whole,
# strided (--stride 10/20/30) and kidnapped (--frames 0:400,650:1000), TUM fr1/rpy, and three 600-frame
# synthetic sequences at 320x240 (the default loop, the same with a blackout of frames 200-299, the random
# room of seed 1). For each config (a partial config over the defaults; none: the defaults) it prints one
# markdown row: ATE (m) with the tracked fraction where under 1, the false loop closures + relocalisations
# of all runs, and the synthetic loop's fps (1000 / the mean ms per frame). Run on an otherwise idle machine; ~6 minutes a config.
#   scripts/standard_runs.sh [BUILD] [CONFIG.yaml ...]
set -euo pipefail
build=${1:-build}
shift || true
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
out=out/standard
configs=("$@")
[[ ${#configs[@]} -gt 0 ]] || configs=("")
[[ -x "$fdslam" ]] || { echo "standard_runs: $fdslam not found (make build first)" >&2; exit 1; }
small=(--frames 600 --width 320 --height 240)
loop=$(synth_once loop "${small[@]}")
blackout=$(synth_once blackout "${small[@]}" --blackout 200:300)
room1=$(synth_once room1 "${small[@]}" --scene random --seed 1)

rk=$data/7scenes_redkitchen
runs=(  # name|sequence|options
  "redkitchen|$rk|" "stride10|$rk|--stride 10" "stride20|$rk|--stride 20" "stride30|$rk|--stride 30"
  "kidnap|$rk|--frames 0:400,650:1000" "fr1_rpy|$data/tum_fr1_rpy|" "synth_loop|$loop|"
  "synth_blackout|$blackout|" "room1|$room1|"
)
{
printf '| config |'
for r in "${runs[@]}"; do printf ' %s |' "${r%%|*}"; done
printf ' false loops + relocs | loop fps |\n|---|'
for _ in "${runs[@]}"; do printf -- '---|'; done
printf -- '---|---|\n'
for cfg in "${configs[@]}"; do
  tag=defaults
  [[ -n "$cfg" ]] && { [[ -f "$cfg" ]] || { echo "standard_runs: $cfg not found" >&2; exit 1; }; tag=$(basename "$cfg" .yaml); }
  printf '| %s |' "$tag"
  false_total=0 fps=nan
  for r in "${runs[@]}"; do
    IFS='|' read -r name seq opts <<< "$r"
    if [[ ! -d "$seq" ]]; then printf ' skipped |'; echo "standard_runs: $seq not found" >&2; continue; fi
    dir=$out/$tag/$name
    mkdir -p "$out/$tag"
    # shellcheck disable=SC2086  # $opts holds several options
    if ! run_fdslam ${cfg:+-c "$cfg"} run "$seq" $opts --no-mesh --out "$dir" > "$dir.log" 2>&1; then
      printf ' failed |'
      continue
    fi
    ate=$(stats_field ate_rmse "$dir/stats.json") tracked=$(stats_field tracked_fraction "$dir/stats.json")
    awk -v a="$ate" -v t="$tracked" 'BEGIN { printf (t < 0.9995 ? " %.4f (%.3f) |" : " %.4f |"), a, t }'
    false_total=$(awk -v s="$false_total" -v l="$(stats_field false_loops "$dir/stats.json")" \
      -v r="$(stats_field false_relocalisations "$dir/stats.json")" 'BEGIN { print s + l + r }')
    [[ $name == synth_loop ]] && fps=$(stats_field fps "$dir/stats.json")
  done
  printf ' %s | %.0f |\n' "$false_total" "$fps"
done
} | tee "$out/table.md"
