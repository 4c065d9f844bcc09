#!/usr/bin/env bash
# make crossval: every candidate setting (configs/crossval/*.yaml, each a partial config over the defaults)
# run on every sequence we have: RedKitchen, TUM fr1/rpy and six synthetic random rooms (textured and
# low-texture, with camera effects, lens distortion, or clean). Prints a table of ATE (m) and tracked
# fraction and each candidate's worst case over all sequences (below), and the pick: the smallest worst
# case (docs/records/tracker.md keeps the tables). CROSSVAL_REUSE=1 reads the runs already in out/crossval instead of
# running them again (only for the same build). Run on an otherwise idle machine; about 3.5 minutes per
# candidate here.
#   scripts/crossval.sh [BUILD] [CANDIDATE.yaml ...]
set -euo pipefail
build=${1:-build}
shift || true
data=${FDSLAM_DATA_DIR:-../shared/data}
fdslam=$build/src/fdslam/app/fdslam
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
out=out/crossval
candidates=("$@")
[[ ${#candidates[@]} -gt 0 ]] || candidates=(configs/crossval/*.yaml)
[[ -x "$fdslam" ]] || { echo "crossval: $fdslam not found (make build first)" >&2; exit 1; }
mkdir -p "$out/data"

# The synthetic rooms: seed, paint, extra synth options. Seeds 31-36 are used nowhere else (the descriptor
# network trains on 1001-1024 and is evaluated on 1-3 and 7).
rooms=(
  "31 textured --camera-effects on"
  "32 mixed --camera-effects on"
  "33 textured --camera-effects on --distortion tum-fr1"
  "34 mixed --camera-effects on --distortion tum-fr1"
  "35 textured"
  "36 mixed"
)
names=() paths=()
for seq in 7scenes_redkitchen tum_fr1_rpy; do
  if [[ -d "$data/$seq" ]]; then
    names+=("$seq") paths+=("$data/$seq")
  else
    echo "crossval: skipping $seq: $data/$seq not found" >&2
  fi
done
for r in "${rooms[@]}"; do
  read -r seed paint extra <<< "$r"
  name="room${seed}_${paint}"
  [[ "$extra" == *camera-effects* ]] && name+="_fx"
  [[ "$extra" == *distortion* ]] && name+="_dist"
  dir="$out/data/$name"
  if [[ ! -f "$dir/groundtruth.txt" ]]; then
    # shellcheck disable=SC2086  # $extra holds several options
    "$fdslam" synth "$dir" --scene random --seed "$seed" --texturing "$paint" --frames 400 \
      --width 320 --height 240 $extra > /dev/null 2>&1 || { echo "crossval: synth $name failed" >&2; exit 1; }
  fi
  names+=("$name") paths+=("$dir")
done

declare -A ate tracked
for cand in "${candidates[@]}"; do
  [[ -f "$cand" ]] || { echo "crossval: candidate $cand not found" >&2; exit 1; }
  c=$(basename "$cand" .yaml)
  mkdir -p "$out/$c"
  for i in "${!names[@]}"; do
    run="$out/$c/${names[$i]}"
    if [[ "${CROSSVAL_REUSE:-0}" == 1 && -f "$run/stats.json" ]]; then
      echo "crossval: $c on ${names[$i]}: reusing $run" >&2
    else
      echo "crossval: $c on ${names[$i]}" >&2
      if ! run_fdslam -c "$cand" run "${paths[$i]}" --no-mesh --out "$run" > "$run.log" 2>&1; then
        echo "crossval: $c on ${names[$i]} failed (see $run.log)" >&2
        ate[$c,$i]=nan tracked[$c,$i]=nan
        continue
      fi
    fi
    ate[$c,$i]=$(stats_field ate_rmse "$run/stats.json")
    tracked[$c,$i]=$(stats_field tracked_fraction "$run/stats.json")
  done
done

# The table (markdown): ATE in m (tracked fraction) per sequence, then two worst cases over the sequences:
#  - regret: ATE over the best ATE any candidate reached there, among the candidates that track within 2 %
#    of the most frames tracked there (one that tracks fewer counts as failed, 1e9). The pick is the
#    candidate with the smallest worst regret: no candidate is privileged, and one that helps a single
#    sequence while hurting another does not win;
#  - vs defaults: ATE over the defaults' (issue 17's rule: no sequence more than 10 % worse).
base=defaults
[[ -n "${ate[$base,0]:-}" ]] || { echo "crossval: the candidates must include $base.yaml" >&2; exit 1; }
declare -A best_ate most_tracked
for i in "${!names[@]}"; do
  most_tracked[$i]=0
  for cand in "${candidates[@]}"; do
    c=$(basename "$cand" .yaml)
    most_tracked[$i]=$(awk -v t="${tracked[$c,$i]}" -v m="${most_tracked[$i]}" \
      'BEGIN { print (t != "nan" && t > m) ? t : m }')
  done
  best_ate[$i]=1e9
  for cand in "${candidates[@]}"; do
    c=$(basename "$cand" .yaml)
    best_ate[$i]=$(awk -v a="${ate[$c,$i]}" -v t="${tracked[$c,$i]}" -v m="${most_tracked[$i]}" \
      -v b="${best_ate[$i]}" 'BEGIN { print (a != "nan" && t >= m - 0.02 && a < b) ? a : b }')
  done
done
pick="" pick_regret=1e18
{
  printf '| candidate |'
  for n in "${names[@]}"; do printf ' %s |' "$n"; done
  printf ' worst regret | worst vs defaults |\n|---|'
  for _ in "${names[@]}"; do printf -- '---|'; done
  printf -- '---|---|\n'
  for cand in "${candidates[@]}"; do
    c=$(basename "$cand" .yaml)
    printf '| %s |' "$c"
    regret=0 vs=0
    for i in "${!names[@]}"; do
      printf ' %.4f (%.3f) |' "${ate[$c,$i]}" "${tracked[$c,$i]}"
      regret=$(awk -v a="${ate[$c,$i]}" -v t="${tracked[$c,$i]}" -v m="${most_tracked[$i]}" \
        -v b="${best_ate[$i]}" -v w="$regret" 'BEGIN {
          r = (a == "nan" || t == "nan" || t < m - 0.02) ? 1e9 : a / b
          printf "%.3f", (r > w ? r : w) }')
      vs=$(awk -v a="${ate[$c,$i]}" -v b="${ate[$base,$i]}" -v w="$vs" 'BEGIN {
          r = (a == "nan" || b == "nan" || b <= 0) ? 1e9 : a / b
          printf "%.3f", (r > w ? r : w) }')
    done
    printf ' %s | %s |\n' "$regret" "$vs"
    if awk -v r="$regret" -v p="$pick_regret" 'BEGIN { exit !(r < p) }'; then pick=$c pick_regret=$regret; fi
  done
  printf '\npick: %s (worst regret %s)\n' "$pick" "$pick_regret"
} | tee "$out/table.md"
echo "crossval: table in $out/table.md" >&2
