#!/usr/bin/env bash
# Installs a kinerr build into a temporary prefix, then configures, builds and runs the
# downstream project in this directory against it (find_package(kinerr), kinerr::kinerr). Also
# checks that README.md shows this project's CMakeLists.txt and main.cpp verbatim.
# Usage: run_consume.sh CMAKE_COMMAND BUILD_DIR SOURCE_DIR
set -euo pipefail
cmake_command="$1"
build_dir="$2"
source_dir="$3"
here="$source_dir/tests/consume"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# README blocks: the fenced block right after the marker comment naming each file.
for file in CMakeLists.txt main.cpp; do
  awk -v marker="<!-- tests/consume/$file -->" '
    $0 == marker { armed = 1; next }
    armed && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$source_dir/README.md" > "$work/readme-$file"
  if ! cmp -s "$work/readme-$file" "$here/$file"; then
    echo "FAIL: README.md's block for tests/consume/$file differs from the file:"
    diff "$here/$file" "$work/readme-$file" || true
    exit 1
  fi
done

"$cmake_command" --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
for f in include/kinerr/app/run.hpp lib/libkinerr.a lib/cmake/kinerr/kinerrConfig.cmake \
         lib/cmake/kinerr/kinerrConfigVersion.cmake lib/cmake/kinerr/kinerrTargets.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: the install has no $f"; ls -R "$work/prefix"; exit 1; }
done
# The installed package must not point back into the source or build tree.
if grep -rq -e "$source_dir/include" -e "$build_dir" "$work/prefix/lib/cmake/kinerr"; then
  echo "FAIL: the installed CMake files refer to the source or build tree"
  exit 1
fi

"$cmake_command" -S "$here" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
"$cmake_command" --build "$work/build" -j 2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/arm_error"

# The version file rejects an incompatible request.
mkdir -p "$work/version"
cat > "$work/version/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(version_check LANGUAGES NONE)
find_package(kinerr 99 QUIET)
if(kinerr_FOUND)
  message(FATAL_ERROR "find_package(kinerr 99) accepted version ${kinerr_VERSION}")
endif()
CMAKE
"$cmake_command" -S "$work/version" -B "$work/version/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  > "$work/version.log" || { cat "$work/version.log"; exit 1; }
echo "installed package consumed: OK"
