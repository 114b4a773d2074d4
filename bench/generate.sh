#!/bin/sh
# End-to-end: `csgen generate` on the paper example, certified vs float-only
# and 1 vs 2 threads, and `csgen verify` on the certified graph, REPS runs
# each (default 5); prints the median wall time of each and the ratios
# measured in this run. Usage: bench/generate.sh [csgen]
# With BASELINE=path/to/an/older/csgen: first the certified paper run of
# both binaries, alternately (so noise falls on both alike), with the ratio
# of their medians and of their seconds per transition; BASELINE_THREADS
# (default 2) threads for those runs; BASELINE_ONLY=1: only that comparison.
set -eu
CSGEN=${1:-build/csgen}
REPS=${REPS:-5}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
run() {  # label, args...
  label=$1; shift
  : > "$TMP/$label"
  i=0
  while [ $i -lt "$REPS" ]; do
    s=$(date +%s.%N)
    "$CSGEN" generate "$@" -q -o "$TMP/graph.json"
    e=$(date +%s.%N)
    awk -v e="$e" -v s="$s" 'BEGIN {print e - s}' >> "$TMP/$label"
    i=$((i + 1))
  done
  median < "$TMP/$label" > "$TMP/$label.median"
  printf '%-28s median %6.2f s over %s runs\n' "$label" "$(cat "$TMP/$label.median")" "$REPS"
}
if [ -n "${BASELINE:-}" ]; then
  for b in baseline current; do : > "$TMP/$b"; done
  i=0
  while [ $i -lt "$REPS" ]; do
    for b in baseline current; do
      bin=$CSGEN; [ $b = baseline ] && bin=$BASELINE
      s=$(date +%s.%N)
      "$bin" generate --threads "${BASELINE_THREADS:-2}" -q -o "$TMP/$b.json"
      e=$(date +%s.%N)
      awk -v e="$e" -v s="$s" 'BEGIN {print e - s}' >> "$TMP/$b"
    done
    i=$((i + 1))
  done
  for b in baseline current; do
    t=$(median < "$TMP/$b")
    n=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(len(d['states']), len(d['transitions']))" "$TMP/$b.json")
    echo "$t $n" > "$TMP/$b.summary"
    printf '%-28s median %6.2f s over %s runs; states, transitions: %s\n' "$b-${BASELINE_THREADS:-2}-thread(s)" "$t" "$REPS" "$n"
  done
  read bt bs bn < "$TMP/baseline.summary"; read ct cs cn < "$TMP/current.summary"
  awk -v bt="$bt" -v ct="$ct" -v bn="$bn" -v cn="$cn" 'BEGIN {
    printf "current / baseline: %.2f (wall), %.2f (seconds per transition)\n", ct / bt, (ct / cn) / (bt / bn) }'
  [ -n "${BASELINE_ONLY:-}" ] && exit 0
fi
run certified-1-thread --threads 1
run certified-2-threads --threads 2
run float-only-1-thread --float-only --threads 1
run float-only-2-threads --float-only --threads 2
c1=$(cat "$TMP/certified-1-thread.median"); c2=$(cat "$TMP/certified-2-threads.median")
f1=$(cat "$TMP/float-only-1-thread.median"); f2=$(cat "$TMP/float-only-2-threads.median")
# The independent checker on the certified graph, 1 and 2 threads.
"$CSGEN" generate --threads 2 -q -o "$TMP/graph.json"
for threads in 1 2; do
  : > "$TMP/verify-$threads"
  i=0
  while [ $i -lt "$REPS" ]; do
    s=$(date +%s.%N)
    "$CSGEN" verify "$TMP/graph.json" --threads $threads > /dev/null
    e=$(date +%s.%N)
    awk -v e="$e" -v s="$s" 'BEGIN {print e - s}' >> "$TMP/verify-$threads"
    i=$((i + 1))
  done
  printf '%-28s median %6.2f s over %s runs\n' "verify-$threads-thread(s)" "$(median < "$TMP/verify-$threads")" "$REPS"
done
v2=$(median < "$TMP/verify-2")
awk -v v2="$v2" -v c2="$c2" 'BEGIN { printf "verify / generate (2 threads): %.2f\n", v2 / c2 }'
awk -v c1="$c1" -v c2="$c2" -v f1="$f1" -v f2="$f2" 'BEGIN {
  printf "certified / float-only: %.2f (1 thread), %.2f (2 threads)\n", c1 / f1, c2 / f2
  printf "1 thread / 2 threads:   %.2f (certified), %.2f (float-only)\n", c1 / c2, f1 / f2
}'
