#!/usr/bin/env bash
# The long fuzzing run (docs/fuzzing.md): builds the harnesses (preset fuzz) and runs each in turn
# from its committed seeds, with a corpus that grows under build/fuzz/long/<harness>/corpus, then
# prints each harness's executions and exec/s. Any crash, leak, UB report or timeout stops that
# harness with its reproducer in build/fuzz/long/<harness>/ and makes the script exit 1.
#
#   scripts/fuzz.sh --runs 10000000                       # every harness, 10M executions each
#   scripts/fuzz.sh --time 3600 --jobs 2 upload_fuzz      # one hour, 2 parallel jobs
#   scripts/fuzz.sh --time 60 medit_read_fuzz gmsh_read_fuzz
#
# --runs N: stop each harness after N executions (-runs); --time S: after S seconds
# (-max_total_time, per job); --jobs J: J jobs on J workers (-jobs/-workers; logs in
# build/fuzz/long/<harness>/fuzz-<n>.log). Default: --time 600 --jobs 1.
set -euo pipefail
cd "$(dirname "$0")/.."
all=(medit_read_fuzz gmsh_read_fuzz sol_read_fuzz upload_fuzz adapt_fuzz)
runs="" time=600 jobs=1 harnesses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --time) time=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    -h | --help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) harnesses+=("$1"); shift ;;
  esac
done
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${harnesses[@]}"

dict_of() {
  case "$1" in
    medit_read_fuzz | sol_read_fuzz) echo "-dict=$PWD/tests/fuzz/medit.dict" ;;
    gmsh_read_fuzz) echo "-dict=$PWD/tests/fuzz/gmsh.dict" ;;
  esac
}

status=0
summary=()
for h in "${harnesses[@]}"; do
  work=build/fuzz/long/$h
  bin=$PWD/build/fuzz/tests/fuzz/$h
  mkdir -p "$work/corpus"
  limit=(-max_total_time="$time")
  [ -z "$runs" ] || limit=(-runs="$runs")
  par=()
  [ "$jobs" -le 1 ] || par=(-jobs="$jobs" -workers="$jobs")
  # shellcheck disable=SC2046
  args=("${limit[@]}" "${par[@]}" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$PWD/$work/" $(dict_of "$h") "$PWD/$work/corpus"
        "$PWD/tests/fuzz/corpus/$h")
  echo "== $h: ${args[*]}"
  start=$(date +%s)
  rc=0
  (cd "$work" && ASAN_OPTIONS=detect_leaks=1 "$bin" "${args[@]}") \
    >"$work/run.log" 2>&1 || rc=$?
  secs=$(($(date +%s) - start))
  logs=("$work/run.log")
  [ "$jobs" -le 1 ] || logs+=("$work"/fuzz-*.log)
  execs=$(cat "${logs[@]}" 2>/dev/null | sed -n 's/^stat::number_of_executed_units: //p' |
          awk '{s += $1} END {print s + 0}')
  line="$h: $execs executions in ${secs}s ($((execs / (secs > 0 ? secs : 1))) exec/s), rc $rc,"
  line+=" corpus $(find "$work/corpus" -type f | wc -l) files"
  if [ "$rc" -ne 0 ]; then
    status=1
    line+=" -- FAILED, see $work/run.log and $work/crash-* leak-* timeout-* oom-*"
  fi
  echo "$line"
  summary+=("$line")
done
echo "== summary"
printf '%s\n' "${summary[@]}"
exit "$status"
