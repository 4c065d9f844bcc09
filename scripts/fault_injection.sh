#!/usr/bin/env bash
# Fault injection (issue 41): wrong loop candidates on purpose (pipeline.experimental.inject_loops: every
# second closed sub-map k gets a candidate to sub-map k-2 at the back-end's pose moved and turned by each
# magnitude below) on RedKitchen, TUM fr1/rpy and the synthetic loop, with the back-end synchronous (a
# repeatable run). Per sequence and magnitude, one markdown row:
#   - verified: the candidates go through the verification; "rejected" counts those refused (all must be, or
#     be corrected to the true pose: stats.json `false` counts what was accepted wrong);
#   - unverified: the candidates go straight into the back-end, with loops.robust_scale 0 (plain least
#     squares) and with the configured default; ATE against the clean run's (target: within 10 %).
#   [ROBUST_SCALE=a] scripts/fault_injection.sh [BUILD]     (~10 minutes on 2 cores; a: the robust runs'
#   loops.robust_scale, default the build's)
set -euo pipefail
build=${1:-build}
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
[[ -x "$fdslam" ]] || { echo "fault_injection: $fdslam not found (make build first)" >&2; exit 1; }
out=out/faults
mkdir -p "$out"
loop=$(synth_once loop --frames 600 --width 320 --height 240)  # the standard runs' synthetic loop
seqs=("redkitchen|$data/7scenes_redkitchen" "fr1_rpy|$data/tum_fr1_rpy" "synth_loop|$loop")
mags=("0.2|5" "0.5|15" "1.0|30")
config() {  # config FILE EVERY T R SKIP ROBUST(or empty for the default)
  {
    echo "pipeline:"
    echo "  synchronous_backend: true"
    [[ -n "$6" ]] && echo "  loops: {robust_scale: $6}"
    echo "  experimental: {inject_loops: {every: $2, translation: $3, rotation_deg: $4, skip_verification: $5}}"
  } > "$1"
}
run() {  # run NAME SEQ CONFIG -> stats.json in $out/NAME
  run_fdslam -c "$3" run "$2" --no-mesh --out "$out/$1" > "$out/$1.log" 2>&1 || echo "fault_injection: $1 failed" >&2
}
field() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$out/$1/stats.json" "$2"; }
injected='sum(1 for c in s["loops"]["candidates"] if c["rank"] == -2)'
inj_false='sum(1 for c in s["loops"]["candidates"] if c["rank"] == -2 and c.get("accepted") and c.get("false"))'
{
echo "| sequence | wrong by | clean ATE | verified: injected / accepted wrong / ATE | unverified, plain: ATE | unverified, robust: ATE |"
echo "|---|---|---|---|---|---|"
for s in "${seqs[@]}"; do
  IFS='|' read -r name seq <<< "$s"
  [[ -d "$seq" ]] || { echo "fault_injection: $seq not found, skipped" >&2; continue; }
  config "$out/clean.yaml" 0 0 0 false ""
  run "$name.clean" "$seq" "$out/clean.yaml"
  clean=$(field "$name.clean" 's["ate_rmse"]')
  for m in "${mags[@]}"; do
    IFS='|' read -r t r <<< "$m"
    tag="$name.${t}m"
    config "$out/v.yaml" 2 "$t" "$r" false ""
    run "$tag.verified" "$seq" "$out/v.yaml"
    config "$out/p.yaml" 2 "$t" "$r" true 0
    run "$tag.plain" "$seq" "$out/p.yaml"
    config "$out/r.yaml" 2 "$t" "$r" true "${ROBUST_SCALE:-}"
    run "$tag.robust" "$seq" "$out/r.yaml"
    printf '| %s | %s m / %s deg | %.4f | %s / %s / %.4f | %.4f | %.4f |\n' "$name" "$t" "$r" "$clean" \
      "$(field "$tag.verified" "$injected")" "$(field "$tag.verified" "$inj_false")" \
      "$(field "$tag.verified" 's["ate_rmse"]')" "$(field "$tag.plain" 's["ate_rmse"]')" \
      "$(field "$tag.robust" 's["ate_rmse"]')"
  done
done
} | tee "$out/table.md"
