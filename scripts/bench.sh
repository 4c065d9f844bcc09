#!/usr/bin/env bash
# make bench: speed and accuracy figures on the real data (Release). Run on an otherwise idle machine.
#  1. fdslam run on 7-Scenes RedKitchen (1000 frames), TUM fr1/rpy and the synthetic loop: ATE, drift per
#     metre, fps, per-stage medians, first vs last 100 frames, peak RSS (from each run's stats.json), and the
#     synthetic loop's reconstruction error.
#  2. The sparse back-end on vs off (--no-backend) on RedKitchen, fr1/rpy and the synthetic loop (noise
#     seeds 1, 2, 3): ATE, drift per metre, front-end fps,
#     BA time per keyframe, features / matches / inlier ratios.
#  3. TSDF integrate + ray-cast side by side with Open3D's VoxelBlockGrid.
#  4. Describing one RedKitchen sub-map (cloud extraction + descriptor network) for point budgets 1024-8192.
#  5. Losing and finding the camera (issue 16): RedKitchen as a fast camera (--stride 10, 20, 30) and as a
#     kidnapped one (--frames 0:400,650:1000), the synthetic loop with a blackout of frames 200-299, and a
#     random synthetic room with loops on and off: tracked fraction, ATE over the written trajectory,
#     relocalisations (and false ones), loops (and false ones).
#  6. Bounded memory (pipeline.map_memory) on the building-scale synthetic sequence: all sub-maps in memory
#     against the default budget and a small one; fps, peak RSS against frames, trajectory differences
#     (scripts/bench_memory.sh).
#  7. Dense tracking frame to frame (frame pyramid, track()) on RedKitchen and fr1/rpy, 2 threads and 1.
set -euo pipefail
build=${1:-build}
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
out=out/bench
mkdir -p "$out"

report() {  # prints the figures of a stats.json without needing python or jq
  grep -E '"(mean_ms|median_ms)"|"(frames|submaps|lost_frames|fps|peak_rss_mb|peak_rss_mb_before_evaluation|ate_rmse|rpe_trans_rmse|map_memory_mb|global_map_memory_mb)"|"(pyramid|tracking|integration|raycast|total|total_first_100|total_last_100)"' "$1" \
    | sed 's/^ */  /; s/,$//'
}

for seq in 7scenes_redkitchen tum_fr1_rpy; do
  if [[ ! -d "$data/$seq" ]]; then echo "skipping $seq: $data/$seq not found"; continue; fi
  # fr1/rpy is read with TUM's fr1 calibration and its lens distortion removed (dataset.camera_preset auto
  # picks it from the folder name; docs/records/camera.md has the measurements).
  echo "== fdslam run $seq"
  run_fdslam run "$data/$seq" --out "$out/$seq"
  report "$out/$seq/stats.json"
done

backend_line() {  # label stats.json
  local ate fps drift
  ate=$(grep -m1 '"ate_rmse"' "$2" | sed 's/.*: *//; s/,$//')
  fps=$(grep -m1 '"fps"' "$2" | sed 's/.*: *//; s/,$//')
  # drift_per_metre's keys are sorted: its first "rmse" line is its own (m of error per m of path).
  drift=$(awk '/"drift_per_metre"/ { f = 1 } f && /"rmse"/ { gsub(/[ ,]/, ""); sub(/"rmse":/, ""); print; exit }' "$2")
  printf '  %-12s ATE %-22s drift/m %-22s fps %s\n' "$1" "$ate" "${drift:--}" "$fps"
}

if [[ ! -d $out/synth ]]; then "$fdslam" synth "$out/synth" --frames 600 >/dev/null; fi
# The synthetic loop with two more noise seeds: one seed's back-end effect is within its run-to-run spread.
for seed in 2 3; do
  if [[ ! -d $out/synth_seed$seed ]]; then "$fdslam" synth "$out/synth_seed$seed" --frames 600 --seed $seed >/dev/null; fi
done
# The synthetic loop with its mesh: reconstruction error against the scene's ground-truth mesh.
echo "== fdslam run synth (600 frames, noise seed 1)"
run_fdslam run "$out/synth" --out "$out/synth_run"
report "$out/synth_run/stats.json"
# Both runs of a pair go to their own folders (never into the data set's), one after the other.
for seq in "$data/7scenes_redkitchen" "$data/tum_fr1_rpy" "$out/synth" "$out/synth_seed2" "$out/synth_seed3"; do
  [[ -d $seq ]] || continue
  name=$(basename "$seq")
  echo "== back-end on vs off: $name"
  run_fdslam run "$seq" --out "$out/${name}_backend" --no-mesh 2>/dev/null >/dev/null
  run_fdslam run "$seq" --out "$out/${name}_no_backend" --no-mesh --no-backend 2>/dev/null >/dev/null
  backend_line "back-end on" "$out/${name}_backend/stats.json"
  backend_line "back-end off" "$out/${name}_no_backend/stats.json"
  grep -E '"(keyframes|total_loop_constraints|median_ba_ms|median_keyframe_ms|median_keypoints|median_matches|median_inlier_ratio)"' \
    "$out/${name}_backend/stats.json" | sed 's/^ */  /; s/,$//'
done

value() {  # key stats.json: the first value of "key"
  grep -m1 "\"$1\"" "$2" | sed 's/.*: *//; s/,$//'
}
recovery_line() {  # label stats.json
  printf '  %-24s frames %-5s lost %-4s tracked %-6.3f ATE %-8.4f relocalisations %s (false %s) loops %s (false %s) fps %.1f\n' \
    "$1" "$(value frames "$2")" "$(value lost_frames "$2")" "$(value tracked_fraction "$2")" \
    "$(value ate_rmse "$2")" "$(grep -c '"target_keyframe"' "$2" || true)" "$(value false_relocalisations "$2")" \
    "$(value accepted "$2")" "$(value false_loops "$2")" "$(value fps "$2")"
}
echo "== losing and finding the camera"
if [[ ! -d $out/synth_blackout ]]; then
  "$fdslam" synth "$out/synth_blackout" --frames 600 --blackout 200:300 >/dev/null
fi
run_fdslam run "$out/synth_blackout" --out "$out/synth_blackout_run" --no-mesh >/dev/null 2>&1
recovery_line "synth blackout 200:300" "$out/synth_blackout_run/stats.json"
# A loop with drift: a random room (seed 1, 320x240, noise on), loops on against loops off (dense and
# learned): the loop at the end lowers the ATE.
if [[ ! -d $out/synth_room1 ]]; then
  "$fdslam" synth "$out/synth_room1" --frames 600 --width 320 --height 240 --scene random --seed 1 >/dev/null
fi
printf 'pipeline:\n  loops:\n    enabled: false\n  place_recognition:\n    enabled: false\n' > "$out/no_loops.yaml"
run_fdslam run "$out/synth_room1" --out "$out/synth_room1_loops" --no-mesh >/dev/null 2>&1
run_fdslam -c "$out/no_loops.yaml" run "$out/synth_room1" --out "$out/synth_room1_no_loops" --no-mesh >/dev/null 2>&1
recovery_line "synth room 1, loops on" "$out/synth_room1_loops/stats.json"
recovery_line "synth room 1, loops off" "$out/synth_room1_no_loops/stats.json"
if [[ -d $data/7scenes_redkitchen ]]; then
  for stride in 10 20 30; do
    run_fdslam run "$data/7scenes_redkitchen" --stride $stride --out "$out/redkitchen_stride$stride" --no-mesh >/dev/null 2>&1
    recovery_line "RedKitchen --stride $stride" "$out/redkitchen_stride$stride/stats.json"
  done
  run_fdslam run "$data/7scenes_redkitchen" --frames 0:400,650:1000 --out "$out/redkitchen_kidnap" --no-mesh >/dev/null 2>&1
  recovery_line "RedKitchen kidnap" "$out/redkitchen_kidnap/stats.json"
fi

echo "== TSDF integrate + ray-cast vs Open3D VoxelBlockGrid (RedKitchen, 200 frames)"
"$build/bench/bench_tsdf_vs_open3d" "$data/7scenes_redkitchen" 200

echo "== saved volumes: codec size and speed (RedKitchen, 200 frames in one volume)"
"$build/bench/bench_volume_codec" "$data/7scenes_redkitchen" 200

echo "== dense tracking frame to frame (RedKitchen 201 frames, fr1/rpy 150; 2 threads and 1)"
"$build/bench/bench_frame_to_frame" --frames 201

echo "== place: sub-map cloud + descriptor network per point budget (RedKitchen, 200 frames)"
"$build/bench/bench_descriptors" "$data/7scenes_redkitchen"

echo "== bounded memory: the building (scripts/bench_memory.sh)"
bash "$(dirname "$0")/bench_memory.sh" "$build"
