#!/bin/bash
# Installs the build tree into a temporary prefix, then configures, builds and runs the
# consumer project against it (find_package(aniquad) + aniquad::fe).
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR(consumer) WORKDIR CMAKE_COMMAND
set -u
build=$1 src=$2 dir=$3 cmake=$4
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$cmake" --install "$build" --prefix "$dir/prefix" > "$dir/install.log" 2>&1 || { tail -20 "$dir/install.log"; echo "FAIL: install"; exit 1; }
"$cmake" -S "$src" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$dir/prefix" \
  > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; echo "FAIL: configure"; exit 1; }
"$cmake" --build "$dir/build" -j2 > "$dir/build.log" 2>&1 || { tail -40 "$dir/build.log"; echo "FAIL: build"; exit 1; }
out=$("$dir/build/consumer") || { echo "$out"; echo "FAIL: consumer exited $?"; exit 1; }
echo "$out"
[[ "$out" =~ ^quads\ [1-9][0-9]*$ ]] || { echo "FAIL: unexpected output"; exit 1; }
echo PASS
