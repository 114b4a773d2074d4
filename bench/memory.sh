#!/bin/sh
# Peak memory and file size of `csgen generate`, and what a compressed graph
# file costs: for the scene (default: the paper's example), REPS runs
# (default 3) of each, alternating, median wall time, the largest peak
# resident set (GNU time), the file's size and its size per transition:
#   - the current build writing graph.json and graph.json.zst,
#   - with BASELINE=path/to/an/older/csgen, that build writing graph.json,
# then `csgen verify` of the plain and the compressed file.
# Usage: bench/memory.sh [csgen] [scene]   (THREADS, default 2)
set -eu
CSGEN=${1:-build/csgen}
SCENE=${2:-}
REPS=${REPS:-3}
THREADS=${THREADS:-2}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
largest() { sort -n | tail -1; }
# label, binary, command args...: one timed run, appended to $TMP/label.{s,kb}
once() {
  label=$1; bin=$2; shift 2
  /usr/bin/time -f '%e %M' -o "$TMP/time" "$bin" "$@" > /dev/null
  read s kb < "$TMP/time"
  echo "$s" >> "$TMP/$label.s"
  echo "$kb" >> "$TMP/$label.kb"
}
labels="plain zst"
[ -n "${BASELINE:-}" ] && labels="baseline $labels"
i=0
while [ $i -lt "$REPS" ]; do
  for l in $labels; do
    case $l in
      baseline) once "$l" "$BASELINE" generate $SCENE --threads "$THREADS" -q -o "$TMP/baseline.json" ;;
      plain) once "$l" "$CSGEN" generate $SCENE --threads "$THREADS" -q -o "$TMP/plain.json" ;;
      zst) once "$l" "$CSGEN" generate $SCENE --threads "$THREADS" -q -o "$TMP/zst.json.zst" ;;
    esac
  done
  once verify-plain "$CSGEN" verify "$TMP/plain.json" --threads "$THREADS"
  once verify-zst "$CSGEN" verify "$TMP/zst.json.zst" --threads "$THREADS"
  i=$((i + 1))
done
transitions=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['transitions']))" "$TMP/plain.json")
for l in $labels verify-plain verify-zst; do
  f=""
  case $l in baseline) f=$TMP/baseline.json ;; plain) f=$TMP/plain.json ;; zst) f=$TMP/zst.json.zst ;; esac
  size=""
  if [ -n "$f" ]; then
    bytes=$(stat -c %s "$f")
    size=$(awk -v b="$bytes" -v n="$transitions" 'BEGIN {printf "file %7.1f MB, %5.1f KB per transition", b / 1e6, b / 1e3 / n}')
  fi
  printf '%-13s median %6.2f s, peak %5d MB  %s\n' "$l" "$(median < "$TMP/$l.s")" "$(($(largest < "$TMP/$l.kb") / 1024))" "$size"
done
echo "($REPS runs each, $THREADS threads, $transitions transitions)"
