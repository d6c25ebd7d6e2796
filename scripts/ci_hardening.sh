#!/usr/bin/env bash
# Hardening stages of CI, after `make test` (.ci/run); developers run them the same way:
#   scripts/ci_hardening.sh [asan] [tsan] [fuzz]       (no argument: all three, in this order)
#   asan  AddressSanitizer + UBSan build (clang) in build-asan/ (RelWithDebInfo at -O1, assertions on;
#         UBSan without alignment and object-size, see UBSAN_SKIPPED);
#         the unit tests test_core, test_structure, test_aero, test_stability, test_study, test_io
#         with leak detection (the slow integration tests are not run here)
#   tsan  ThreadSanitizer build (clang) in build-tsan/ of ccflutter and test_integration; the runner tests
#         (test_integration "[runner]~[cache]"), which drive build-tsan/ccflutter itself
#   fuzz  libFuzzer target fuzz_config (clang, build-fuzz/) on a copy of fuzz/corpus for
#         FUZZ_SECONDS (45); a crash leaves its input in build-fuzz/artifacts/. Then the
#         command-line target fuzz_cli (built in build-asan/ on its sanitized library, so after
#         the asan stage only the CLI sources compile) on fuzz/corpus_cli for FUZZ_CLI_SECONDS
#         (30); artifacts in build-asan/fuzz-artifacts/
# Only the targets a stage needs are built. Each stage prints its time; the first failure stops.
set -euo pipefail
cd "$(dirname "$0")/.."

JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
FUZZ_SECONDS=${FUZZ_SECONDS:-45}
FUZZ_CLI_SECONDS=${FUZZ_CLI_SECONDS:-30}
# clang at -O1 -g1 (assertions on): sanitizer builds compile much faster than at -O2 -g and still
# run the tests in reasonable time; line tables are enough for the reports' stacks. clang, not gcc:
# gcc's UBSan instrumentation of the Eigen-heavy sources doubled the ASan build (609 s against
# 300 s on the 2-core machine).
SANITIZER_CMAKE=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
                 "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1"
                 -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
UNIT_TESTS=(test_core test_structure test_aero test_stability test_study test_io)
timings=()

stage() {  # stage NAME COMMAND...: run, time, remember
  local name=$1 start end
  shift
  echo "=== hardening: $name" >&2
  start=$(date +%s)
  "$@"
  end=$(date +%s)
  timings+=("$name: $((end - start)) s")
  echo "=== hardening: $name done in $((end - start)) s" >&2
}

# UBSan without its alignment and object-size checks: at -O1 those two doubled the compile time of
# the Eigen-heavy sources (src/stability/roots.cpp: 95 CPU-s with all of -fsanitize=undefined, 41 with
# ASan alone, 71 with ASan + alignment, 83 with ASan + object-size, 39 with every other UBSan check),
# and both are covered otherwise: ASan itself reports every out-of-bounds access that object-size
# would, and Eigen's own unaligned-array assertions are on (no NDEBUG here).
UBSAN_SKIPPED=alignment,object-size

asan_configure() {
  cmake -S . -B build-asan "${SANITIZER_CMAKE[@]}" -DCCFLUTTER_SANITIZE=address,undefined \
    -DCCFLUTTER_NO_SANITIZE=$UBSAN_SKIPPED \
    -DCCFLUTTER_FUZZ_CLI=ON >/dev/null
}

asan_build() {
  asan_configure
  cmake --build build-asan -j "$JOBS" --target "${UNIT_TESTS[@]}"
}

asan_test() {
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  local t
  for t in "${UNIT_TESTS[@]}"; do
    echo "--- $t (ASan+UBSan)" >&2
    (cd build-asan && "./$t")
  done
}

tsan_build() {
  cmake -S . -B build-tsan "${SANITIZER_CMAKE[@]}" -DCCFLUTTER_SANITIZE=thread >/dev/null
  cmake --build build-tsan -j "$JOBS" --target ccflutter test_integration
  # The runner tests must drive the TSan executable, not another build's.
  if ! grep -aq "$(pwd)/build-tsan/ccflutter" build-tsan/test_integration; then
    echo "hardening: build-tsan/test_integration does not run build-tsan/ccflutter" >&2
    return 1
  fi
}

tsan_test() {
  # oneTBB is not instrumented: its queue and arena hand-offs are invisible to TSan, hence the
  # suppressions file (scripts/tsan.supp; every entry says why).
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$(pwd)/scripts/tsan.supp"
  # Not the cache tests ([cache]: damaged entries, two processes sharing a cache, SIGKILL): they
  # are about files and processes, not threads, and took 328 of the stage's 421 s under TSan. The
  # in-process cache reads and writes run in the rerun and SIGINT tests here.
  (cd build-tsan && ./test_integration "[runner]~[cache]")
}

fuzz_build() {
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DCCFLUTTER_FUZZ=ON -DCCFLUTTER_TESTS=OFF >/dev/null
  cmake --build build-fuzz -j "$JOBS" --target fuzz_config
}

fuzz_run() {
  # New inputs go to a scratch corpus (the first folder); the committed seeds stay as they are.
  rm -rf build-fuzz/corpus build-fuzz/artifacts
  mkdir -p build-fuzz/corpus build-fuzz/artifacts
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    build-fuzz/fuzz_config -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/ build-fuzz/corpus fuzz/corpus
}

fuzz_cli_build() {
  asan_configure
  cmake --build build-asan -j "$JOBS" --target fuzz_cli
}

fuzz_cli_run() {
  rm -rf build-asan/fuzz-corpus build-asan/fuzz-artifacts
  mkdir -p build-asan/fuzz-corpus build-asan/fuzz-artifacts
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    build-asan/fuzz_cli -max_total_time="$FUZZ_CLI_SECONDS" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build-asan/fuzz-artifacts/ build-asan/fuzz-corpus \
    fuzz/corpus_cli
}

stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(asan tsan fuzz)
for s in "${stages[@]}"; do
  case "$s" in
    asan) stage "asan build" asan_build; stage "asan+ubsan unit tests" asan_test ;;
    tsan) stage "tsan build" tsan_build; stage "tsan runner tests" tsan_test ;;
    fuzz) stage "fuzz build" fuzz_build; stage "fuzz ${FUZZ_SECONDS} s" fuzz_run
          stage "fuzz_cli build" fuzz_cli_build; stage "fuzz_cli ${FUZZ_CLI_SECONDS} s" fuzz_cli_run ;;
    *) echo "usage: $0 [asan] [tsan] [fuzz]" >&2; exit 2 ;;
  esac
done
echo "=== hardening stage times:" >&2
printf '  %s\n' "${timings[@]}" >&2
