#!/bin/sh
# Issue 17: `csgen-mpi generate --mpi` on 1, 2 and 3 ranks (oversubscribed on
# this machine), with 1 and 2 threads per rank, writes the file the plain
# one-process csgen writes, apart from timing statistics (same_file.py).
# Scenes: the channel and segment-triangle certified (few rounds), the notch
# float-only (many rounds, thousands of hypotheses: the dynamic hand-out of
# chunks and the counters' merge are exercised).
# Usage: same_graph_any_ranks.sh CSGEN CSGEN_MPI MPIRUN SOURCE_DIR
set -eu
CSGEN=$1 CSGEN_MPI=$2 MPIRUN=$3 SRC=$4
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# (Open MPI refuses root unless told; CI runs as root in a container.)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
status=0
for case in "channel.json" "segment_triangle.json" "notch_two_links.json --float-only"; do
  set -- $case
  scene=$1; shift
  "$CSGEN" generate "$SRC/scenes/$scene" "$@" -q -o "$TMP/one.json"
  matrix="1_1 2_1 2_2 3_1"
  [ "$scene" = notch_two_links.json ] && matrix="2_2 3_1"  # (the slow one: fewer runs)
  for ranks_threads in $matrix; do
    ranks_threads=$(echo "$ranks_threads" | tr _ ' ')
    set -- $ranks_threads
    ranks=$1 threads=$2
    set -- $case
    shift
    "$MPIRUN" -np "$ranks" "$CSGEN_MPI" generate "$SRC/scenes/$scene" "$@" --mpi --threads "$threads" -q -o "$TMP/mpi.json"
    printf '%s %s, %s ranks x %s threads: ' "$scene" "$*" "$ranks" "$threads"
    python3 "$SRC/tests/mpi/same_file.py" "$TMP/one.json" "$TMP/mpi.json" || status=1
  done
done
exit $status
