#!/usr/bin/env bash
# Installs a kinerr build into a temporary prefix, then configures, builds and runs the
# downstream project in this directory against it (find_package(kinerr), kinerr::kinerr alone).
# Also checks that README.md shows this project's CMakeLists.txt and main.cpp verbatim, that no
# installed header of the numerics includes nlohmann/json, yaml-cpp or Cairo, and that
# `COMPONENTS app` gives kinerr::app.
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
for f in include/kinerr/app/run.hpp lib/libkinerr.a lib/libkinerr_app.a \
         lib/cmake/kinerr/kinerrConfig.cmake lib/cmake/kinerr/kinerrConfigVersion.cmake \
         lib/cmake/kinerr/kinerrTargets.cmake lib/cmake/kinerr/kinerrAppTargets.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: the install has no $f"; ls -R "$work/prefix"; exit 1; }
done
# The installed package must not point back into the source or build tree.
if grep -rq -e "$source_dir/include" -e "$build_dir" "$work/prefix/lib/cmake/kinerr"; then
  echo "FAIL: the installed CMake files refer to the source or build tree"
  exit 1
fi

# kinerr::kinerr's headers are Eigen-only (the application's JSON, YAML and Cairo stay in app/).
if grep -rlE '#include [<"](nlohmann/|yaml-cpp/|cairo)' "$work/prefix/include/kinerr/core" \
     "$work/prefix/include/kinerr/circle" "$work/prefix/include/kinerr/se2"; then
  echo "FAIL: the headers above of kinerr::kinerr include nlohmann/json, yaml-cpp or Cairo"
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
# COMPONENTS app loads kinerr::app.
mkdir -p "$work/app"
cat > "$work/app/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(app_check LANGUAGES CXX)
find_package(kinerr 0.1 REQUIRED COMPONENTS app)
if(NOT TARGET kinerr::app OR NOT TARGET kinerr::kinerr)
  message(FATAL_ERROR "find_package(kinerr COMPONENTS app) did not define both targets")
endif()
CMAKE
"$cmake_command" -S "$work/app" -B "$work/app/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  > "$work/app.log" || { cat "$work/app.log"; exit 1; }
echo "installed package consumed: OK"
