#!/bin/sh
# Scaling of `csgen generate` with the chain and the polygon (issue 16): for
# each number of links L and polygon vertices N, a scene made by one rule —
# A the regular N-gon of circumradius 2 turned by 0.1 rad (vertices rounded
# to 4 decimals), B a chain of L links of length 1.5, no joint limits,
# automatic seeds — generated certified and float-only on 1 thread, one run
# each (TIMEOUT seconds at most, default 600). Prints one row per scene and
# the growth exponents of the certified time fitted by least squares over
# log L and log N (python3). Usage: bench/scaling.sh [csgen] ["L values"] ["N values"]
set -eu
CSGEN=${1:-build/csgen}
LINKS=${2:-"1 2 3 4"}
VERTICES=${3:-"3 4 8 16 32"}
TIMEOUT=${TIMEOUT:-600}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
printf '| links | vertices | states | transitions | hypothesized | pieces | certified s | float-only s | certified / float-only |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for L in $LINKS; do
  for N in $VERTICES; do
    python3 - "$N" "$L" > "$TMP/scene.json" <<'PY'
import json, math, sys
n, links = int(sys.argv[1]), int(sys.argv[2])
verts = [[f"{2 * math.cos(2 * math.pi * i / n + 0.1):.4f}", f"{2 * math.sin(2 * math.pi * i / n + 0.1):.4f}"] for i in range(n)]
print(json.dumps({"name": f"{n}-gon, {links} links", "units": "mm", "polygon": {"vertices": verts},
                  "chain": {"links": ["1.5"] * links}}))
PY
    row=""
    for mode in certified float; do
      flag=""; [ $mode = float ] && flag="--float-only"
      s=$(date +%s.%N)
      if timeout "$TIMEOUT" "$CSGEN" generate "$TMP/scene.json" --auto-seeds $flag --threads 1 -q -o "$TMP/$mode.json"; then
        e=$(date +%s.%N)
        echo "$e $s" | awk '{printf "%.2f", $1 - $2}' > "$TMP/$mode.t"
      else
        echo "> $TIMEOUT" > "$TMP/$mode.t"; rm -f "$TMP/$mode.json"
      fi
    done
    if [ -f "$TMP/certified.json" ]; then
      counts=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); s=d['stats']; print(len(d['states']), len(d['transitions']), s['hypothesized'], s['witness']['pieces'], sep=' | ')" "$TMP/certified.json")
    else
      counts="– | – | – | –"
    fi
    ct=$(cat "$TMP/certified.t"); ft=$(cat "$TMP/float.t")
    ratio=$(echo "$ct $ft" | awk '$1 ~ /^[0-9.]+$/ && $2 ~ /^[0-9.]+$/ && $2 > 0 {printf "%.2f", $1 / $2; exit} {print "–"}')
    printf '| %s | %s | %s | %s | %s | %s |\n' "$L" "$N" "$counts" "$ct" "$ft" "$ratio" | tee -a "$TMP/rows"
    rm -f "$TMP/certified.json" "$TMP/float.json"
  done
done > "$TMP/table"
cat "$TMP/table"
python3 - "$TMP/rows" <<'PY'
import math, sys
rows = []
for line in open(sys.argv[1]):
    c = [x.strip() for x in line.strip().strip('|').split('|')]
    try:
        rows.append((int(c[0]), int(c[1]), float(c[6]), int(c[3])))
    except ValueError:
        pass  # (timed out)
rows = [r for r in rows if r[2] > 0]
if len(rows) < 3:
    sys.exit(0)
# least squares: log t = a + b log L + c log N
X = [(1.0, math.log(L), math.log(N)) for L, N, t, _ in rows]
y = [math.log(t) for _, _, t, _ in rows]
def solve(X, y):
    n = len(X[0]); A = [[sum(x[i] * x[j] for x in X) for j in range(n)] for i in range(n)]
    b = [sum(x[i] * yy for x, yy in zip(X, y)) for i in range(n)]
    for i in range(n):  # Gauss-Jordan
        p = max(range(i, n), key=lambda r: abs(A[r][i])); A[i], A[p] = A[p], A[i]; b[i], b[p] = b[p], b[i]
        for r in range(n):
            if r != i:
                f = A[r][i] / A[i][i]
                A[r] = [a - f * c for a, c in zip(A[r], A[i])]; b[r] -= f * b[i]
    return [b[i] / A[i][i] for i in range(n)]
a, bl, bn = solve(X, y)
print(f"\ncertified time ~ L^{bl:.2f} N^{bn:.2f} (least squares over {len(rows)} scenes)")
Xs = [(1.0, math.log(L), math.log(N)) for L, N, t, T in rows if T > 0]
ys = [math.log(t / T) for L, N, t, T in rows if T > 0]
if len(Xs) >= 3:
    a2, cl, cn = solve(Xs, ys)
    print(f"certified time per transition ~ L^{cl:.2f} N^{cn:.2f}")
PY
