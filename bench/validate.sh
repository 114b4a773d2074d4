#!/bin/sh
# `csgen validate` on csgen's own float-only graph of a scene (the first
# foreign implementation) against `csgen generate` (certified) on the same
# scene, alternately in one run, REPS runs each (default 5): the medians,
# their ratio, the ratio at 1 and 2 threads, and `csgen verify` on the
# validation report. Usage: bench/validate.sh [csgen] [scene]
set -eu
CSGEN=${1:-build/csgen}
SCENE=${2:-paper}
REPS=${REPS:-5}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
timed() {  # file, command...
  out=$1; shift
  s=$(date +%s.%N)
  "$@" > /dev/null
  e=$(date +%s.%N)
  awk -v e="$e" -v s="$s" 'BEGIN {print e - s}' >> "$out"
}
"$CSGEN" generate "$SCENE" --float-only --threads 2 -q -o "$TMP/float.json"
for label in generate-1 validate-1 generate-2 validate-2; do : > "$TMP/$label"; done
i=0
while [ $i -lt "$REPS" ]; do
  for threads in 1 2; do
    timed "$TMP/generate-$threads" "$CSGEN" generate "$SCENE" --threads $threads -q -o "$TMP/graph.json"
    # validate exits 1 when it refutes something; a clean float graph must not.
    timed "$TMP/validate-$threads" "$CSGEN" validate "$SCENE" "$TMP/float.json" --threads $threads -q -o "$TMP/report.json"
  done
  i=$((i + 1))
done
for label in generate-1 validate-1 generate-2 validate-2; do
  median < "$TMP/$label" > "$TMP/$label.median"
  printf '%-28s median %6.2f s over %s runs\n' "$label-thread(s)" "$(cat "$TMP/$label.median")" "$REPS"
done
"$CSGEN" validate "$SCENE" "$TMP/float.json" --threads 2 -o "$TMP/report.json" | sed -n '4,6p'
: > "$TMP/verify"
timed "$TMP/verify" "$CSGEN" verify "$TMP/report.json" --threads 2
printf '%-28s %6.2f s (one run)\n' "verify-report-2-threads" "$(cat "$TMP/verify")"
awk -v g1="$(cat "$TMP/generate-1.median")" -v v1="$(cat "$TMP/validate-1.median")" \
    -v g2="$(cat "$TMP/generate-2.median")" -v v2="$(cat "$TMP/validate-2.median")" 'BEGIN {
  printf "validate / generate: %.2f (1 thread), %.2f (2 threads)\n", v1 / g1, v2 / g2
  printf "validate 1 thread / 2 threads: %.2f\n", v1 / v2
}'
