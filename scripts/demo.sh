#!/usr/bin/env bash
# make demo: what fdslam can do today, on the built-in synthetic sequence (and the real data if present).
set -euo pipefail
fdslam=${1:-build/src/fdslam/app/fdslam}
out=out/demo
data=${FDSLAM_DATA_DIR:-../shared/data}
mkdir -p "$out"
start=$(date +%s.%N)

echo "== 1. Render the synthetic loop sequence (600 frames, 640x480, with sensor noise)"
"$fdslam" synth "$out/synth" --frames 600 --noise on --seed 1

echo
echo "== 2. Inspect it"
"$fdslam" info "$out/synth"

echo
echo "== 3. Run SLAM on it (dense sub-maps + feature back-end; trajectory, mesh, errors against the exact ground truth)"
"$fdslam" run "$out/synth" --out "$out/run" --report

echo
echo "== 4. Evaluate a published trajectory (TUM fr1/xyz: published RGBD-SLAM estimate vs motion capture)"
if [[ -d "$data/tum_fr1_xyz_trajectories" ]]; then
  "$fdslam" eval ate "$data/tum_fr1_xyz_trajectories/groundtruth.txt" \
    "$data/tum_fr1_xyz_trajectories/rgbdslam_estimate.txt" --save-json "$out/fr1_xyz_ate.json"
  "$fdslam" eval rpe "$data/tum_fr1_xyz_trajectories/groundtruth.txt" \
    "$data/tum_fr1_xyz_trajectories/rgbdslam_estimate.txt" --delta 1 --delta-unit s --save-json "$out/fr1_xyz_rpe.json"
else
  echo "(skipped: $data/tum_fr1_xyz_trajectories not found; set FDSLAM_DATA_DIR)"
fi

end=$(date +%s.%N)
echo
echo "== Outputs"
echo "  synthetic sequence (TUM layout): $out/synth  (ground-truth mesh: $out/synth/scene_mesh.ply)"
echo "  SLAM outputs:                    $out/run  (trajectory.txt mesh.ply submaps.txt timing.csv stats.json)"
echo "  the run's report (open it):      $out/run/report.html"
[[ -f "$out/fr1_xyz_ate.json" ]] && echo "  fr1/xyz ATE/RPE as JSON:         $out/fr1_xyz_ate.json $out/fr1_xyz_rpe.json"
awk -v s="$start" -v e="$end" 'BEGIN { printf "  demo took %.1f s (after the build)\n", e - s }'
