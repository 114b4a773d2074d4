#!/bin/sh
# Issue 17: `csgen-mpi verify --mpi` on 1, 2 and 3 ranks gives the plain
# csgen's verdict: the same counts, the same failures (--all), the same exit
# code, for a sound graph file and for one with two transitions broken (a
# piece's centre moved: its parametric Krawczyk test fails).
# Usage: verify_any_ranks.sh CSGEN CSGEN_MPI MPIRUN SOURCE_DIR
set -eu
CSGEN=$1 CSGEN_MPI=$2 MPIRUN=$3 SRC=$4
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
"$CSGEN" generate "$SRC/scenes/channel.json" -q -o "$TMP/good.json"
python3 - "$TMP/good.json" "$TMP/bad.json" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
n = len(g["transitions"])
from fractions import Fraction
for idx in (n // 3, 2 * n // 3):  # two transitions, far apart
    p = g["transitions"][idx]["certificate"]["segments"][0]["pieces"][0]
    # The centre moved by 10 radii: the zero leaves the tube, the test fails.
    moved = Fraction(p["centre"][0]) + 10 * Fraction(p["radius"][0])
    p["centre"][0] = f"{moved.numerator}/{moved.denominator}"
json.dump(g, open(sys.argv[2], "w"))
PY
status=0
for file in good bad; do
  set +e
  "$CSGEN" verify "$TMP/$file.json" --all --json > "$TMP/one.out"
  want=$?
  set -e
  spread=0
  for ranks in 1 2 3; do
    for threads in 1 2; do
      set +e
      CSGEN_DEBUG_FARM=1 "$MPIRUN" -np $ranks "$CSGEN_MPI" verify "$TMP/$file.json" --mpi --all --json --threads $threads > "$TMP/mpi.out" 2> "$TMP/mpi.err"
      got=$?
      set -e
      # (every rank checked some of the transitions: the work was spread.
      # Whether a rank gets work before rank 0 has read the whole small file
      # depends on the machine's load: required of one multi-rank run per
      # file, reported for the others.)
      all_ranks=1
      for r in $(seq 0 $((ranks - 1))); do
        if ! grep -q "^verify: rank $r of $ranks checked [1-9]" "$TMP/mpi.err"; then
          echo "$file, $ranks ranks x $threads: rank $r checked no transition"; all_ranks=0
        fi
      done
      if [ $ranks -gt 1 ] && [ $all_ranks -eq 1 ]; then spread=$((spread + 1)); fi
      if [ $ranks -eq 1 ] && [ $all_ranks -eq 0 ]; then status=1; fi
      # (mpirun's exit code is rank 0's: 0 verified, 1 rejected)
      if [ $got -ne $want ]; then echo "$file, $ranks ranks x $threads: exit $got, plain csgen $want"; status=1; fi
      if python3 - "$TMP/one.out" "$TMP/mpi.out" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for r in (a, b):
    r.pop("seconds")
sys.exit(0 if a == b else 1)
PY
      then echo "$file, $ranks ranks x $threads threads: the same report (exit $got)"
      else echo "$file, $ranks ranks x $threads threads: another report"; cat "$TMP/one.out" "$TMP/mpi.out"; status=1
      fi
    done
  done
  if [ $spread -eq 0 ]; then echo "$file: in no run on several ranks did every rank check a transition"; status=1; fi
done
# Without --all: stopped at the first failure, the report is the one-thread
# plain run's (the same first failure, the same counts up to it).
set +e
"$CSGEN" verify "$TMP/bad.json" --json --threads 1 > "$TMP/one.out"
want=$?
for ranks in 2 3; do
  "$MPIRUN" -np $ranks "$CSGEN_MPI" verify "$TMP/bad.json" --mpi --json > "$TMP/mpi.out" 2> /dev/null
  got=$?
  if [ $got -ne $want ] || ! python3 - "$TMP/one.out" "$TMP/mpi.out" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for r in (a, b):
    r.pop("seconds")
sys.exit(0 if a == b else 1)
PY
  then echo "bad, $ranks ranks, without --all: another report (exit $got, plain $want)"; cat "$TMP/one.out" "$TMP/mpi.out"; status=1
  else echo "bad, $ranks ranks, without --all: the same report (exit $got)"
  fi
done
set -e
exit $status
