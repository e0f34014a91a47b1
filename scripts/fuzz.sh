#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ into build-fuzz/ (clang++-14, ASan + UBSan) and runs
# each for SECONDS (default 60) on a copy of its seed corpus, after replaying its regression
# inputs (fuzz/regressions/NAME/). Exit 1 on the first finding (the input is in
# build-fuzz/findings/NAME/). FUZZERS="a b" runs only those; FUZZ_JOBS=N runs N at a time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build_dir=${TWTLKIT_FUZZ_BUILD_DIR:-$root/build-fuzz}
all="formula trace scenario model instance bound_certificate allocation_certificate fleet_message"
fuzzers=${FUZZERS:-$all}
jobs=${FUZZ_JOBS:-1}
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# A build dir configured before keeps its other options: .ci/run points TWTLKIT_FUZZ_BUILD_DIR at
# its sanitizer build (fuzzers and tests in one tree), where TWTLKIT_BUILD_TESTS stays ON.
fresh=()
if [ ! -f "$build_dir/CMakeCache.txt" ]; then fresh=(-DTWTLKIT_BUILD_TESTS=OFF -DTWTLKIT_BUILD_BENCH=OFF); fi
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DTWTLKIT_BUILD_FUZZERS=ON \
  -DTWTLKIT_WERROR="$([ "${CI:-}" = true ] && echo ON || echo OFF)" "${fresh[@]}" \
  "${launcher[@]}" >/dev/null
targets=()
for f in $fuzzers; do targets+=("${f}_fuzzer"); done
cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}"
[ "${FUZZ_BUILD_ONLY:-}" = true ] && exit 0

run_one() {
  local name=$1 exe="$build_dir/fuzz/$1_fuzzer"
  local work="$build_dir/corpus/$name" findings="$build_dir/findings/$name" log="$build_dir/logs/$name.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  cp -n "$root/fuzz/corpus/$name"/* "$work"/ 2>/dev/null || true
  local dict=()
  case $name in
    formula) dict=(-dict="$root/fuzz/formula.dict") ;;
    trace) dict=(-dict="$root/fuzz/trace.dict") ;;
    scenario) dict=(-dict="$root/fuzz/yaml.dict") ;;
    fleet_message) dict=(-dict="$root/fuzz/fleet.dict") ;;
    *) dict=(-dict="$root/fuzz/json.dict") ;;
  esac
  if [ -d "$root/fuzz/regressions/$name" ] && [ -n "$(ls -A "$root/fuzz/regressions/$name")" ]; then
    "$exe" -rss_limit_mb=2048 -timeout=20 "$root/fuzz/regressions/$name"/* >"$log.regressions" 2>&1 ||
      { echo "fuzz $name: a regression input fails (see $log.regressions)"; return 1; }
  fi
  # yaml-cpp's scanner costs about 1,400 instructions per byte (callgrind on the replay build),
  # so scenario inputs are capped at 4 KB (the seeds are at most 2.6 KB); the others at 8 KB.
  local max_len=8192
  [ "$name" = scenario ] && max_len=4096
  if "$exe" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" >"$log" 2>&1; then
    echo "fuzz $name: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') executions in ${seconds} s, no finding"
  else
    echo "fuzz $name: FINDING (see $log and $findings/)"
    return 1
  fi
}

status=0
running=0
for f in $fuzzers; do
  run_one "$f" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || status=1; running=$((running - 1)); fi
done
while [ "$running" -gt 0 ]; do wait -n || status=1; running=$((running - 1)); done
exit $status
