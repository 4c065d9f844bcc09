#!/usr/bin/env bash
# The place-recognition tables of docs/records/place/README.md: `fdslam bench reloc` with all four methods on fr1/rpy
# (never trained on), RedKitchen (a training scene) and held-out random rooms (seeds 1-3, textured and
# textureless, 300 frames at 320x240; the training rooms are seeds 1001-1024), then `fdslam bench retrieval`
# on 10-frame fragments of the rooms and of fr1/rpy.
#   scripts/bench_place.sh FDSLAM DATA_DIR OUT_DIR [MODEL]
set -euo pipefail
fdslam=${1:?usage: bench_place.sh FDSLAM DATA_DIR OUT_DIR [MODEL]}
data=${2:?usage: bench_place.sh FDSLAM DATA_DIR OUT_DIR [MODEL]}
out=${3:?usage: bench_place.sh FDSLAM DATA_DIR OUT_DIR [MODEL]}
model=()
[[ -n "${4:-}" ]] && model=(--model "$4")
mkdir -p "$out/rooms"
for seed in 1 2 3; do
  for paint in textured textureless; do
    room="$out/rooms/room${seed}_${paint}"
    [[ -f "$room/groundtruth.txt" ]] ||
      "$fdslam" synth "$room" --scene random --seed "$seed" --texturing "$paint" --frames 300 \
        --width 320 --height 240 > /dev/null
  done
done
run() {  # NAME DATASET PAIRS
  echo "== $1"
  "$fdslam" bench reloc "$2" --methods orb,fpfh,learned,combined --pairs "$3" "${model[@]}" \
    --json "$out/reloc_$1.json" 2> /dev/null
}
run fr1_rpy "$data/tum_fr1_rpy" 500
run redkitchen "$data/7scenes_redkitchen" 500
for room in "$out"/rooms/room*; do run "$(basename "$room")" "$room" 50; done
"$fdslam" dataset "$out/fragments_rooms" "$out"/rooms/room* --fragment 10 > /dev/null 2>&1
"$fdslam" dataset "$out/fragments_rpy" "$data/tum_fr1_rpy" --fragment 10 > /dev/null 2>&1
for f in rooms rpy; do
  echo "== retrieval $f"
  "$fdslam" bench retrieval "$out/fragments_$f" "${model[@]}" --json "$out/retrieval_$f.json" 2> /dev/null
done
