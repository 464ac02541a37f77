#!/usr/bin/env bash
# The one command that runs every test: the cargo tests (unit, integration, benches built,
# doc tests), then the CMake build of the C library and C tests in build/, then ctest.
# Works from a clean clone on a machine with cargo, cmake (>= 3.22), a C and C++ compiler
# and pkg-config (.ci/run installs the last three when missing; valgrind adds memcheck runs).
set -euo pipefail
cd "$(dirname "$0")/.."

jobs="${BXI_JOBS:-$(nproc 2>/dev/null || echo 2)}"

echo "== cargo test --all-targets"
cargo test --all-targets --locked
echo "== cargo test -p robust (the patched predicate crate, vendor/robust)"
cargo test -p robust --locked
echo "== cargo test --doc"
cargo test --doc --locked
echo "== cmake configure (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
echo "== cmake build"
cmake --build build --parallel "$jobs"
echo "== ctest"
ctest --test-dir build --output-on-failure --parallel "$jobs"
echo "== all tests passed"
