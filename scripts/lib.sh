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
