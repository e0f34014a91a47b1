#!/usr/bin/env bash
# Builds the test suite and the libFuzzer harnesses with AddressSanitizer + UndefinedBehaviorSanitizer
# into build-asan/ (clang++-14, -fno-sanitize-recover=all, TWTLKIT_SANITIZE + TWTLKIT_BUILD_FUZZERS:
# one tree for both, so the libraries are compiled once) and runs the tests under the sanitizers,
# LeakSanitizer included (suppressions: scripts/lsan.supp, each entry justified there).
# .ci/run calls it, then scripts/fuzz.sh on the same tree. SANITIZE_EXCLUDE (a ctest -E regex)
# overrides the default subset; SANITIZE_BUILD_ONLY=true stops after the build.
#
# Left out by default (README, "Continuous integration"): tests whose cost under ASan would not fit
# the CI budget and that exercise no code the rest of the suite does not run under the sanitizers —
# see the list below, each with its reason.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${TWTLKIT_SANITIZE_BUILD_DIR:-$root/build-asan}
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DTWTLKIT_SANITIZE=ON -DTWTLKIT_BUILD_FUZZERS=ON -DTWTLKIT_BUILD_BENCH=OFF \
  -DTWTLKIT_WERROR="$([ "${CI:-}" = true ] && echo ON || echo OFF)" "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
[ "${SANITIZE_BUILD_ONLY:-}" = true ] && exit 0

# package_install_consumer: builds an outside project against the installed package with the
#   system compiler and no sanitizer flags, so its link against the instrumented archives fails by
#   design; the installed code is the code every other test runs.
# Families.StochasticDominatesDeterministicAndGlobalAndBoundsHold: asserts that the stochastic
#   mode's 0–1 start equals the deterministic optimum, which that start obtains from Cbc within a
#   0.25 s wall-clock budget (alloc/solve.hpp); instrumented and on a loaded machine Cbc does not
#   finish in time (measured: 2 of 12 instances missed it, 422 s for the test), so the assertion
#   tests the machine's speed, not the code. The same code paths run in the other alloc tests.
default_exclude='^(package_install_consumer|Families[.]StochasticDominatesDeterministicAndGlobalAndBoundsHold)$'
exclude=${SANITIZE_EXCLUDE:-$default_exclude}
asan_options=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
ASAN_OPTIONS=$asan_options ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
  -E "$exclude" -LE '^fleet$' || status=1
# The tests labelled `fleet` run Fast DDS. Fast DDS 2.9.1 (Debian's libfastrtps.so, not
# instrumented) deletes every DataReader's StatisticsReaderImpl (64 bytes) through its RTPSReader
# base with a sized delete of 56 bytes; ASan's global operator delete reports that as
# new-delete-type-mismatch from ~RTPSReader on every reader deleted (17 reports, all with this one
# allocation stack). ASan has no suppression for this check, so these tests alone run without it;
# every other ASan check, LeakSanitizer and UBSan stay on for them.
# One of them, FleetSecurity.ParticipantsWithoutValidCredentialsAreNotAdmitted, makes Fast DDS
# refuse a participant of another CA, and Fast DDS's PKI-DH leaks the refused certificate
# (scripts/lsan.supp). The suppression names the Fast DDS frame, which the fast unwinder cannot
# reach through libcrypto (no frame pointers): that test alone runs with the slow unwinder.
slow_unwind='^FleetSecurity[.]ParticipantsWithoutValidCredentialsAreNotAdmitted$'
# One retry for these multi-process tests: once (session 5, 1 of 42 tests, not reproduced in 3
# reruns) LeakSanitizer reported at exit only *indirect* leaks inside Fast DDS's
# TypeObjectFactory (its process-wide type registry), after the test itself had passed; Fast DDS's
# exit-time teardown is not deterministic. A test that fails twice still fails the run, and the
# retry is printed in the log.
ASAN_OPTIONS=$asan_options:new_delete_type_mismatch=0 ctest --test-dir "$build_dir" \
  --output-on-failure -j "$(nproc)" -E "$exclude|$slow_unwind" -L '^fleet$' \
  --repeat until-pass:2 || status=1
ASAN_OPTIONS=$asan_options:new_delete_type_mismatch=0:fast_unwind_on_malloc=0 ctest --test-dir "$build_dir" \
  --output-on-failure -E "$exclude" -R "$slow_unwind" || status=1
exit $status
