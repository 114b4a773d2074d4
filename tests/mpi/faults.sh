#!/bin/sh
# Issue 17: how `csgen-mpi generate --mpi` ends when something goes wrong.
# - Bad input (a scene that is not there, an output that cannot be written):
#   exit 2, csgen's one line once (rank 0's), no graph file.
# - A rank killed mid-run (SIGKILL to rank 1, the notch scene): mpirun ends
#   the whole job (MPI's default error handler), non-zero exit, no graph file.
# Usage: faults.sh CSGEN CSGEN_MPI MPIRUN SOURCE_DIR
set -u
CSGEN=$1 CSGEN_MPI=$2 MPIRUN=$3 SRC=$4
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
fail() { echo "FAIL: $*"; exit 1; }

"$MPIRUN" -np 2 "$CSGEN_MPI" generate "$TMP/missing.json" --mpi -o "$TMP/g.json" 2> "$TMP/err"
rc=$?
[ $rc -eq 2 ] || fail "missing scene: exit $rc, expected 2"
[ "$(grep -c '^csgen: error: .*missing.json: cannot open file' "$TMP/err")" -eq 1 ] || fail "missing scene: not one csgen line: $(cat "$TMP/err")"
[ ! -e "$TMP/g.json" ] || fail "missing scene: a graph file was written"

"$MPIRUN" -np 2 "$CSGEN_MPI" generate "$SRC/scenes/channel.json" --mpi -o "$TMP/no/such/dir/g.json" 2> "$TMP/err"
rc=$?
[ $rc -eq 2 ] || fail "unwritable output: exit $rc, expected 2"
[ "$(grep -c '^csgen: error: -o: ' "$TMP/err")" -eq 1 ] || fail "unwritable output: not one csgen line: $(cat "$TMP/err")"

# The plain csgen has no MPI: --mpi is an argument error.
"$CSGEN" generate "$SRC/scenes/channel.json" --mpi -o "$TMP/g.json" 2> "$TMP/err"
rc=$?
[ $rc -eq 2 ] || fail "plain csgen --mpi: exit $rc, expected 2"
grep -q '^csgen: error: --mpi: this csgen was built without MPI' "$TMP/err" || fail "plain csgen --mpi: $(cat "$TMP/err")"

# A rank killed while the BFS runs.
"$MPIRUN" -np 2 "$CSGEN_MPI" generate "$SRC/scenes/notch_two_links.json" --mpi -q -o "$TMP/g.json" 2> "$TMP/err" &
job=$!
victim=""
for _ in $(seq 1 100); do
  sleep 0.1
  for pid in $(pgrep -f "csgen-mpi generate .*$TMP/g.json"); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then victim=$pid; fi
  done
  [ -n "$victim" ] && break
done
[ -n "$victim" ] || { kill "$job"; fail "rank 1 never started"; }
sleep 1
kill -9 "$victim"
wait "$job"
rc=$?
[ $rc -ne 0 ] || fail "a killed rank: exit 0"
[ ! -e "$TMP/g.json" ] || fail "a killed rank: a graph file was written"
echo "faults: bad input exit 2 with one line; a killed rank: exit $rc, no file; mpirun said:"
grep -v '^-*$' "$TMP/err" | head -4
exit 0
