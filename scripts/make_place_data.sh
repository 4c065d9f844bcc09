#!/usr/bin/env bash
# The descriptor network's training data (docs/records/place/README.md): random rooms rendered by `fdslam synth`
# (seeds 1001.., disjoint from the evaluation rooms 1..99) and RedKitchen, cut into 5-frame fragments by
# `fdslam dataset`.
#   scripts/make_place_data.sh FDSLAM OUT_DIR [ROOMS] [REDKITCHEN_DIR]
set -euo pipefail
fdslam=${1:?usage: make_place_data.sh FDSLAM OUT_DIR [ROOMS] [REDKITCHEN_DIR]}
out=${2:?usage: make_place_data.sh FDSLAM OUT_DIR [ROOMS] [REDKITCHEN_DIR]}
rooms=${3:-24}
redkitchen=${4:-}
paints=(textured textureless mixed)
mkdir -p "$out/sequences"
seqs=()
for ((r = 0; r < rooms; ++r)); do
  seed=$((1001 + r))
  paint=${paints[$((r % 3))]}
  seq="$out/sequences/room${seed}_${paint}"
  [[ -f "$seq/groundtruth.txt" ]] ||
    "$fdslam" synth "$seq" --scene random --seed "$seed" --texturing "$paint" --frames 300 \
      --width 320 --height 240 > /dev/null
  seqs+=("$seq")
done
[[ -n "$redkitchen" ]] && seqs+=("$redkitchen")
"$fdslam" dataset "$out/fragments" "${seqs[@]}" --fragment 5
