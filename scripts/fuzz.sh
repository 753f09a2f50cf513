#!/usr/bin/env bash
# Runs Strata's libFuzzer targets (fuzz/, built with STRATA_BUILD_FUZZERS) for SECONDS each and prints a table of
# executions and coverage. Usage: scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...] (default: every target).
# Each target's corpus grows in BUILD_DIR/fuzz/corpus/TARGET between runs; it starts from seeds that
# strata_fuzz_seeds writes (and, for g2o, the small files of ../shared/data/posegraph when present). A crash, a hang
# (an input taking over 1 s), a leak, a sanitizer report or an allocation over 1 GiB fails the run: the input is
# kept in BUILD_DIR/fuzz/artifacts/ and the exit status is non-zero. FUZZ_SEED fixes libFuzzer's random seed (CI: the
# same mutations each run); unset, each run explores anew.
set -euo pipefail

if (($# < 2)); then
  echo "usage: scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
fuzz="$build/fuzz"
dict="$root/fuzz/dict"

# target: executable, dictionary
declare -A binary=(
  [g2o]=pose_graph [toro]=pose_graph [scene]=scene [scene_graph]=scene_graph [vocabulary]=vocabulary
  [descriptors]=descriptors [dataset_info]=dataset_info [dataset_odometry]=dataset_odometry
  [dataset_scan]=dataset_scan [dataset_features]=dataset_features [dataset_detections]=dataset_detections
  [dataset_truth]=dataset_truth)
declare -A dictionary=(
  [g2o]=g2o [toro]=toro [scene]=scene [scene_graph]=json [vocabulary]=vocabulary [descriptors]=vecs
  [dataset_info]=dataset_json [dataset_odometry]=tum [dataset_scan]=ply [dataset_features]=features
  [dataset_detections]=dataset_json [dataset_truth]=dataset_json)
all=(g2o toro scene scene_graph vocabulary descriptors dataset_info dataset_odometry dataset_scan dataset_features
     dataset_detections dataset_truth)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ -n ${binary[$t]:-} ]] || { echo "fuzz: no target '$t' (targets: ${all[*]})" >&2; exit 2; }
done

seeds="$fuzz/seeds"
rm -rf "$seeds"
"$fuzz/strata_fuzz_seeds" "$seeds" >/dev/null
data=${STRATA_DATA_DIR:-$root/../shared/data}
if [[ -d $data/posegraph ]]; then
  find "$data/posegraph" -name '*.g2o' -size -16k -exec cp {} "$seeds/g2o/" \;
fi
mkdir -p "$fuzz/artifacts" "$fuzz/logs"

failed=0
printf '%-20s %8s %12s %10s %8s %8s %8s  %s\n' target seconds executions exec/s cov features corpus result
for t in "${targets[@]}"; do
  corpus="$fuzz/corpus/$t"
  log="$fuzz/logs/$t.log"
  mkdir -p "$corpus"
  status=0
  "$fuzz/strata_fuzz_${binary[$t]}" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=1024 -print_final_stats=1 \
    ${FUZZ_SEED:+-seed="$FUZZ_SEED"} \
    -dict="$dict/${dictionary[$t]}.dict" -artifact_prefix="$fuzz/artifacts/$t-" "$corpus" "$seeds/$t" \
    >"$log" 2>&1 || status=$?
  done_line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  field() { sed -n "s/.* $1: \([0-9]*\).*/\1/p" <<<"$done_line"; }
  stat() { sed -n "s/^stat::$1: *\([0-9]*\).*/\1/p" "$log" | tail -1; }
  result=ok
  if ((status != 0)); then
    result="FAILED (status $status, log $log)"
    failed=1
  fi
  printf '%-20s %8s %12s %10s %8s %8s %8s  %s\n' "$t" "$seconds" "$(stat number_of_executed_units)" \
    "$(stat average_exec_per_sec)" "$(field cov)" "$(field ft)" "$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$done_line")" \
    "$result"
  if ((status != 0)); then
    grep -E 'ERROR|SUMMARY|what\(\)|Test unit written' "$log" | head -8 >&2 || true
  fi
done
exit $failed
