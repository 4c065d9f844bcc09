#!/usr/bin/env bash
# The outputs that a change meant to leave behaviour alone must leave alone (the house issues' rule):
# `fdslam run` with --no-backend and with the back-end on RedKitchen, TUM fr1/rpy, fr1/rpy_b and a 300-frame
# synthetic loop, each into OUT_DIR/<name>[_nobackend]/. Compare two snapshots with
# scripts/compare_runs.py A B (trajectories byte for byte, stats.json key by key apart from timings).
# Run it for the build before a change and the one after, one after the other. ~2-4 minutes a build.
# CONFIG.yaml (optional) is given to every run with -c: with `pipeline: {synchronous_backend: true}` the
# runs with the back-end are repeatable too, so that they compare exactly (builds from before that key
# existed refuse it).
#   scripts/behaviour_snapshot.sh FDSLAM_BINARY OUT_DIR [CONFIG.yaml]
set -euo pipefail
fdslam=${1:?usage: behaviour_snapshot.sh FDSLAM_BINARY OUT_DIR}
out=${2:?usage: behaviour_snapshot.sh FDSLAM_BINARY OUT_DIR}
config=${3:-}
data=${FDSLAM_DATA_DIR:-../shared/data}
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
[[ -x "$fdslam" ]] || { echo "behaviour_snapshot: $fdslam is not an executable" >&2; exit 1; }
mkdir -p "$out"
synth=out/behaviour_data/synth300  # shared by both snapshots: the renderer is not what is compared
[[ -f $synth/groundtruth.txt ]] || "$fdslam" synth "$synth" --frames 300 > /dev/null 2>&1
seqs=("redkitchen|$data/7scenes_redkitchen" "fr1_rpy|$data/tum_fr1_rpy" "fr1_rpy_b|$data/tum_fr1_rpy_b"
      "synth300|$synth")
for s in "${seqs[@]}"; do
  IFS='|' read -r name seq <<< "$s"
  if [[ ! -d $seq ]]; then echo "behaviour_snapshot: skipping $name ($seq not found)" >&2; continue; fi
  for mode in nobackend backend; do
    dir=$out/${name}_$mode
    opts=(--no-mesh)
    [[ -n $config ]] && opts+=(-c "$config")
    [[ $mode == nobackend ]] && opts+=(--no-backend)
    echo "behaviour_snapshot: $name ($mode)" >&2
    run_fdslam run "$seq" "${opts[@]}" --out "$dir" > "$dir.log" 2>&1 || echo "  failed: see $dir.log" >&2
  done
done
