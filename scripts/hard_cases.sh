#!/usr/bin/env bash
# The hard cases of loop and relocalisation decisions (issue 41): real sequences with large strides and jumps
# into little overlap, synthetic rooms textureless and with large steps, a building of identical rooms. Every
# loop and relocalisation decision of every run is counted true or false against the ground truth
# (eval::check_match, 0.1 m / 5 degrees; stats.json `false`), by scripts/hard_cases_table.py, which prints one
# markdown row per run and a total; the exit status is 1 when any accepted decision was false.
#   scripts/hard_cases.sh [BUILD] [CONFIG.yaml] [NAME_FILTER]     (~15 minutes on 2 cores)
# Outputs under out/hard/<config>/<run>/ (stats.json of each run), the table in out/hard/<config>/table.md.
set -euo pipefail
build=${1:-build}
cfg=${2:-}
filter=${3:-}
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
[[ -x "$fdslam" ]] || { echo "hard_cases: $fdslam not found (make build first)" >&2; exit 1; }
tag=defaults
[[ -n "$cfg" ]] && { [[ -f "$cfg" ]] || { echo "hard_cases: $cfg not found" >&2; exit 1; }; tag=$(basename "$cfg" .yaml); }
out=out/hard
mkdir -p "$out/$tag"
small=(--width 320 --height 240)
loop=$(synth_once loop --frames 600 "${small[@]}")  # the standard runs' synthetic loop
textureless1=$(synth_once textureless1 --frames 600 --scene random --seed 1 --texturing textureless "${small[@]}")
textureless2=$(synth_once textureless2 --frames 600 --scene random --seed 2 --texturing textureless "${small[@]}")
# 640x480: at 320x240 the tracker loses the corridor's close walls (too few inliers at the coarse model)
identical=$(synth_once identical --scene building --identical-rooms --frames 4200)

rk=$data/7scenes_redkitchen rpy=$data/tum_fr1_rpy rpyb=$data/tum_fr1_rpy_b
runs=(  # name|sequence|options
  "rk_stride40|$rk|--stride 40" "rk_stride50|$rk|--stride 50" "rk_stride60|$rk|--stride 60"
  "rk_jump_a|$rk|--frames 0:250,500:750" "rk_jump_b|$rk|--frames 0:150,450:600,850:1000"
  "rk_jump_c|$rk|--frames 0:300,700:1000 --stride 5"
  "rpy_stride3|$rpy|--stride 3" "rpy_stride5|$rpy|--stride 5" "rpy_jump|$rpy|--frames 0:50,90:150"
  "rpyb_stride3|$rpyb|--stride 3" "rpyb_stride5|$rpyb|--stride 5"
  "synth_stride6|$loop|--stride 6" "synth_stride10|$loop|--stride 10"
  "textureless1_stride4|$textureless1|--stride 4"
  "textureless2_stride4|$textureless2|--stride 4"
  "identical_rooms|$identical|" "identical_rooms_stride2|$identical|--stride 2"
)
ran=()  # the table shows these runs only (not those an earlier run left in the folder)
for r in "${runs[@]}"; do
  IFS='|' read -r name seq opts <<< "$r"
  [[ -n "$filter" && ! $name =~ $filter ]] && continue
  ran+=("$name")
  dir=$out/$tag/$name
  if [[ ! -d "$seq" ]]; then echo "hard_cases: $seq not found, $name skipped" >&2; rm -rf "$dir"; continue; fi
  # shellcheck disable=SC2086  # $opts holds several options
  run_fdslam ${cfg:+-c "$cfg"} run "$seq" $opts --no-mesh --out "$dir" > "$dir.log" 2>&1 ||
    echo "hard_cases: $name failed (see $dir.log)" >&2
done
python3 "$(dirname "$0")/hard_cases_table.py" "$out/$tag" "${ran[@]}" | tee "$out/$tag/table.md"
