#!/usr/bin/env bash
# Runs every fuzz target for a fixed number of executions (`make fuzz`).
#   fuzz/run.sh BUILD_DIR [TARGET...]
# BUILD_DIR holds the targets (BUILD_DIR/fuzz/fuzz_<name>, a CSGEN_FUZZ build).
# Each target starts from its seed corpus and its regressions (read only;
# new inputs go to BUILD_DIR/fuzz-work/<name>/corpus) with a per-input time
# limit, a memory limit and leak detection; a finding is written to
# BUILD_DIR/fuzz-work/<name>/findings/ (copy it into fuzz/regressions/<name>/
# once understood). Prints per target the executions run and the result;
# exits 1 when any target found something.
#
# Executions per target: FUZZ_RUNS_<name> (e.g. FUZZ_RUNS_verify=2000), else
# the defaults below, chosen so the whole run takes about 10-15 minutes on
# 2 cores (docs/reliability.md). FUZZ_SCALE multiplies every default.
set -uo pipefail
build=$(cd "$1" && pwd); shift
src=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(number scene cf foreign verify)

declare -A runs=([number]=300000 [scene]=150000 [cf]=400000 [foreign]=50000 [verify]=10000)
declare -A max_len=([number]=2048 [scene]=8192 [cf]=1024 [foreign]=16384 [verify]=65536)
declare -A timeout=([number]=10 [scene]=10 [cf]=10 [foreign]=10 [verify]=30)
scale=${FUZZ_SCALE:-1}

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
export TMPDIR=${TMPDIR:-/tmp}
[[ -x /usr/lib/llvm-16/bin/llvm-symbolizer ]] && export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-16/bin/llvm-symbolizer

summary=()
status=0
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  [[ -x "$exe" ]] || { echo "fuzz: $exe is not built" >&2; exit 2; }
  var="FUZZ_RUNS_$t"
  n=${!var:-$(( ${runs[$t]} * scale ))}
  work="$build/fuzz-work/$t"
  rm -rf "$work/findings"
  mkdir -p "$work/corpus" "$work/findings"
  log="$work/log.txt"
  echo "== fuzz $t: $n executions, -timeout=${timeout[$t]} s per input, -rss_limit_mb=2048, leaks detected (log $log)"
  start=$(date +%s)
  "$exe" -runs="$n" -timeout="${timeout[$t]}" -rss_limit_mb=2048 -malloc_limit_mb=2048 -detect_leaks=1 \
         -max_len="${max_len[$t]}" -seed=1 -print_final_stats=1 \
         -artifact_prefix="$work/findings/" "$work/corpus" "$src/corpus/$t" "$src/regressions/$t" >"$log" 2>&1
  rc=$?
  secs=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [[ -z "$execs" ]] && execs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$log" | tail -1)
  found=$(ls "$work/findings" 2>/dev/null | wc -l)
  cov=$(grep -E "^#[0-9]+" "$log" | tail -1 | sed -n 's/.*cov: \([0-9]*\) ft: \([0-9]*\).*/cov \1 ft \2/p')
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  slowest=$(sed -n 's/^stat::slowest_unit_time_sec: *//p' "$log" | tail -1)
  if [[ $rc -eq 0 && $found -eq 0 ]]; then
    result="no finding"
  else
    result="FINDING (exit $rc): $(ls "$work/findings" | tr '\n' ' ')"
    grep -m1 -E "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|csgen fuzz finding|terminate called|SUMMARY" "$log" || true
    status=1
  fi
  echo "   $t: ${execs:-?} executions in ${secs} s ($cov, peak RSS ${rss:-?} MB, slowest input ${slowest:-?} s); $result"
  summary+=("$(printf '%-8s %10s executions %6s s  %-20s %5s MB  %s' "$t" "${execs:-?}" "$secs" "$cov" "${rss:-?}" "$result")")
done
echo
echo "fuzz summary ($(date -u +%Y-%m-%d), $(nproc) cores)"
printf '%s\n' "${summary[@]}"
exit $status
