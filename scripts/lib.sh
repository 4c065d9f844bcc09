# Shared by the measurement scripts (bench.sh, crossval.sh, standard_runs.sh); they set $fdslam first.

# `fdslam ARGS...`; `fdslam run` exits 3 when the run failed (under half the frames posed): its stats.json is
# still a result, so that exit code counts as success here.
run_fdslam() {
  local rc=0
  "$fdslam" "$@" || rc=$?
  [[ $rc == 3 ]] && echo "note: fdslam $* reported a failed run (exit 3)" >&2 && rc=0
  return $rc
}

# stats_field NAME stats.json -> the first value of NAME, or "nan" when absent (no python or jq needed).
stats_field() {
  local v
  v=$(grep -m1 "\"$1\"" "$2" | sed 's/.*: *//; s/,$//') || true
  echo "${v:-nan}"
}

# synth_once NAME OPTIONS... -> prints out/synth/NAME after `fdslam synth` has written it there with OPTIONS,
# once: the measurement scripts share these sequences (a folder without groundtruth.txt, written last, is an
# interrupted one and is written again). The log goes to out/synth/NAME.log.
synth_once() {
  local dir=out/synth/$1
  shift
  if [[ ! -f $dir/groundtruth.txt ]]; then
    mkdir -p out/synth
    rm -rf "$dir"
    "$fdslam" synth "$dir" "$@" > "$dir.log" 2>&1 || { echo "fdslam synth $dir failed (see $dir.log)" >&2; return 1; }
  fi
  echo "$dir"
}
