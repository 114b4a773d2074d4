#!/bin/sh
# Installs csgen from the build tree into a temporary prefix, then configures,
# builds and runs examples/cmake-consumer against it (a separate CMake
# project: find_package(csgen REQUIRED), csgen::csgen), and checks what it
# prints. Usage: consumer.sh BUILD_DIR SOURCE_DIR
set -eu
BUILD=$1
SOURCE=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log"
test -f "$TMP/prefix/lib/cmake/csgen/csgenConfig.cmake"
test -f "$TMP/prefix/lib/cmake/csgen/csgenConfigVersion.cmake"
test -f "$TMP/prefix/include/csgen/csgen.h"
# The Python module comes with the package (Debian's layout).
PYTHONPATH="$TMP/prefix/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c \
  "import csgen; s = csgen.load_scene('paper'); assert csgen.classify(csgen.load_scene('$SOURCE/scenes/segment_triangle.json'), '3,0 3,-5/2')['cf'] == ['e0-v0']; print('python:', s)"
cmake -S "$SOURCE/examples/cmake-consumer" -B "$TMP/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$TMP/prefix" > "$TMP/configure.log"
cmake --build "$TMP/consumer" > "$TMP/build.log" || { cat "$TMP/build.log"; exit 1; }
"$TMP/consumer/consumer" > "$TMP/out.txt"
cat "$TMP/out.txt"
# The paper's seed is a 2-dimensional state (8 unknowns, 6 equations);
# (3, 0) -> (3, -5/2) has exactly the CF {e0-v0} and is free.
grep -q '^certified {v0-e0, v1-e1, v2-e2}: dimension 2, ' "$TMP/out.txt"
grep -q '^classified {e0-v0}, free$' "$TMP/out.txt"
grep -q '^bad input: cf: PC "v7-e0": polygon A has no vertex v7 (it has v0..v2)$' "$TMP/out.txt"
# The property-test example (csgen::testing, RapidCheck): the correct float
# classifier has the property, the one with the planted tolerance bug is
# caught.
cmake -S "$SOURCE/examples/property-test" -B "$TMP/property" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$TMP/prefix" > "$TMP/configure-property.log"
cmake --build "$TMP/property" > "$TMP/build-property.log" || { cat "$TMP/build-property.log"; exit 1; }
RC_PARAMS="seed=20261215" "$TMP/property/float_classifier_test" > "$TMP/property.txt" 2>&1 || { cat "$TMP/property.txt"; exit 1; }
grep -q '^\[  PASSED  \] 2 tests' "$TMP/property.txt"
grep -q 'Falsifiable after' "$TMP/property.txt"
echo "property example: passed, planted bug caught"
