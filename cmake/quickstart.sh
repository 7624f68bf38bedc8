#!/usr/bin/env bash
# The README's two commands (and the sanitizer variant):
#   bash cmake/quickstart.sh demo       install what is missing, build, run the plate case end to end
#   bash cmake/quickstart.sh test       install what is missing, build, run the whole test suite
#   bash cmake/quickstart.sh test-asan  the same with AddressSanitizer + UndefinedBehaviorSanitizer
#   bash cmake/quickstart.sh fuzz-asan  the sanitizer build's aniquad through 1000 seeded input mutations
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
what=${1:-demo}
jobs=${ANIQUAD_JOBS:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

bash cmake/install_deps.sh

configure_and_build() {  # $1 build dir, rest: cmake options (ANIQUAD_TARGET: one target only)
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j"$jobs" ${ANIQUAD_TARGET:+--target "$ANIQUAD_TARGET"}
}

case "$what" in
  demo)
    configure_and_build build
    mkdir -p out
    ./build/fe_bridge/aniquad mesh --case plate --picture -o out/plate.h5
    ;;
  test)
    configure_and_build build
    ctest --test-dir build -j"$jobs" --output-on-failure --timeout 900
    ;;
  test-asan)
    configure_and_build build-asan -DANIQUAD_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
    # cmake/lsan.supp: third-party process-lifetime allocations only (tests that start MPI
    # get full stacks for it, see aniquad_full_stacks); ANIQUAD_TEST_QUICK: the few heavy
    # property tests run fewer seeds.
    ANIQUAD_TEST_QUICK=1 ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      LSAN_OPTIONS=suppressions=$here/cmake/lsan.supp \
      ctest --test-dir build-asan -j"$jobs" --output-on-failure --timeout 1800
    ;;
  fuzz-asan)
    ANIQUAD_TARGET=aniquad configure_and_build build-asan -DANIQUAD_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
    ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0 LSAN_OPTIONS=suppressions=$here/cmake/lsan.supp \
      /usr/bin/python3 tests/fe_bridge/fuzz_cli.py build-asan/fe_bridge/aniquad /tmp/aniquad_fuzz \
      --count "${ANIQUAD_FUZZ_COUNT:-1000}" --seed "${ANIQUAD_FUZZ_SEED:-1}" --jobs "$jobs"
    ;;
  *)
    echo "usage: $0 demo|test|test-asan|fuzz-asan" >&2
    exit 1
    ;;
esac
