#!/usr/bin/env bash
# Issue 19's two-session measurement on RedKitchen (docs/records/map_storage.md). A single run of all 1000 frames;
# frames 0:500 saved as a map; frames 500:1000 run in it (extending it), and localised in it only. Prints a
# markdown table: ATE (the two sessions' trajectories together, one alignment), tracked fraction, the first
# relocalised frame, the map on disk, and each mesh against the fusion of the ground-truth poses (fdslam
# fuse), aligned by its trajectory's ATE alignment. ~4 minutes on an otherwise idle machine. SPLIT moves the
# split from frame 500 (the outputs then go to out/map_sessions_SPLIT).
#   scripts/map_sessions.sh [BUILD] [SPLIT]
set -euo pipefail
build=${1:-build}
split=${2:-500}
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
if ! [[ $split =~ ^[0-9]+$ ]] || ((10#$split < 1 || 10#$split > 999)); then
  echo "map_sessions: SPLIT must be a frame between 1 and 999, not '$split'" >&2
  exit 2
fi
out=out/map_sessions
[[ $split == 500 ]] || out=out/map_sessions_$split
rk=$data/7scenes_redkitchen
[[ -x "$fdslam" ]] || { echo "map_sessions: $fdslam not found (make build first)" >&2; exit 1; }
[[ -d "$rk" ]] || { echo "map_sessions: $rk not found (set FDSLAM_DATA_DIR)" >&2; exit 1; }
mkdir -p "$out"
quiet() { run_fdslam "$@" > /dev/null 2>&1; }

quiet run "$rk" --out "$out/single"
quiet run "$rk" --frames "0:$split" --out "$out/a" --no-mesh --save-map "$out/map_a"
quiet run "$rk" --frames "$split:1000" --out "$out/b" --map "$out/map_a" --save-map "$out/map_b"
quiet run "$rk" --frames "$split:1000" --out "$out/localise" --map "$out/map_a" --localise-only --no-mesh
quiet fuse "$rk" --origin world --out "$out/reference.ply"
cat "$out/a/trajectory.txt" "$out/b/trajectory.txt" > "$out/joint.txt"
cat "$out/a/groundtruth.txt" "$out/b/groundtruth.txt" > "$out/joint_gt.txt"
cat "$out/a/trajectory.txt" "$out/localise/trajectory.txt" > "$out/joint_localise.txt"
quiet eval ate "$out/joint_gt.txt" "$out/joint.txt" --save-json "$out/ate_joint.json"
quiet eval ate "$out/joint_gt.txt" "$out/joint_localise.txt" --save-json "$out/ate_localise.json"
quiet eval recon "$out/single/mesh.ply" "$out/reference.ply" --align "$out/single/groundtruth.txt" \
  "$out/single/trajectory.txt" --save-json "$out/recon_single.json"
quiet eval recon "$out/b/mesh.ply" "$out/reference.ply" --align "$out/joint_gt.txt" "$out/joint.txt" \
  --save-json "$out/recon_extended.json"

first_reloc() { grep -m1 '"frame": [0-9]' "$1" | sed 's/.*: *//; s/,$//' || echo "-"; }
disk() { du -sm "$1" | cut -f1; }
echo "| run | ATE (m) | tracked | first relocalised frame | map on disk (MB) | mesh accuracy mean (m) | coverage mean (m) | completeness (2 cm) | fps |"
echo "|---|---|---|---|---|---|---|---|---|"
printf "| single, 0:1000 | %.4f | %s | - | - | %.4f | %.4f | %.4f | %.1f |\n" \
  "$(stats_field ate_rmse "$out/single/stats.json")" "$(stats_field tracked_fraction "$out/single/stats.json")" \
  "$(stats_field mean "$out/recon_single.json")" \
  "$(grep -A4 '"coverage_m"' "$out/recon_single.json" | grep '"mean"' | sed 's/.*: *//; s/,$//')" \
  "$(stats_field completeness "$out/recon_single.json")" "$(stats_field fps "$out/single/stats.json")"
printf "| 0:$split saved, then $split:1000 --map (both sessions) | %.4f | %s | %s | %s | %.4f | %.4f | %.4f | %.1f |\n" \
  "$(stats_field rmse "$out/ate_joint.json")" "$(stats_field tracked_fraction "$out/b/stats.json")" \
  "$(first_reloc "$out/b/stats.json")" "$(disk "$out/map_b")" "$(stats_field mean "$out/recon_extended.json")" \
  "$(grep -A4 '"coverage_m"' "$out/recon_extended.json" | grep '"mean"' | sed 's/.*: *//; s/,$//')" \
  "$(stats_field completeness "$out/recon_extended.json")" "$(stats_field fps "$out/b/stats.json")"
printf "| $split:1000 --map --localise-only (with 0:$split) | %.4f | %s | %s | %s | - | - | - | %.1f |\n" \
  "$(stats_field rmse "$out/ate_localise.json")" "$(stats_field tracked_fraction "$out/localise/stats.json")" \
  "$(first_reloc "$out/localise/stats.json")" "$(disk "$out/map_a")" "$(stats_field fps "$out/localise/stats.json")"
