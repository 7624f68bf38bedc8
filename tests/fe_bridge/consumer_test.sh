#!/bin/bash
# Installs the build tree into a temporary prefix, then configures, builds and runs the
# consumer project against it (find_package(aniquad) + aniquad::fe).
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR(consumer) WORKDIR CMAKE_COMMAND
set -u
build=$1 src=$2 dir=$3 cmake=$4
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$cmake" --install "$build" --prefix "$dir/prefix" > "$dir/install.log" 2>&1 || { tail -20 "$dir/install.log"; echo "FAIL: install"; exit 1; }
"$cmake" -S "$src" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$dir/prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; echo "FAIL: configure"; exit 1; }
"$cmake" --build "$dir/build" -j2 > "$dir/build.log" 2>&1 || { tail -40 "$dir/build.log"; echo "FAIL: build"; exit 1; }
# A serial user of api.hpp compiles without MPI's (or HDF5's, cairo's) flags: they are the
# library's private dependencies, linked only.
if grep -Eq "openmpi|hdf5|cairo" "$dir/build/compile_commands.json"; then
  grep -Eo -- "-I[^ ]*(openmpi|hdf5|cairo)[^ ]*|-isystem [^ ]*(openmpi|hdf5|cairo)[^ ]*" "$dir/build/compile_commands.json" | sort -u
  echo "FAIL: the consumer's compile command carries MPI/HDF5/cairo flags"; exit 1
fi
out=$("$dir/build/consumer") || { echo "$out"; echo "FAIL: consumer exited $?"; exit 1; }
echo "$out"
[[ "$out" =~ ^quads\ [1-9][0-9]*$ ]] || { echo "FAIL: unexpected output"; exit 1; }
echo PASS
