#!/usr/bin/env bash
# The test suite under the sanitizers (docs/robustness.md):
#   asan  the engine, CLI, reader and headless-rendering tests built with AddressSanitizer and
#         UndefinedBehaviorSanitizer (gcc, build-asan/); the first report fails its test.
#   tsan  the desktop lab's engine-thread hand-off under ThreadSanitizer (gcc, build-tsan/):
#         the GUI tests that run, pause, reset, save and shear on the engine thread while the
#         window reads its published state, under Xvfb.
# usage (from anywhere): bash scripts/sanitize.sh [asan|tsan|all] [--fast]
# JOBS=N sets the build and test parallelism (default: the number of cores).
#   --fast   leave out the tests that take minutes even without a sanitizer (the calibrations,
#            the band-formation tests, the sweep with MPI); the whole asan run takes about 40
#            minutes on 2 cores (2,122 s for its tests, 2026-12-18), tsan about 3 after its build.
# The long acceptance tests of the diagnosis (triaxlab_hidden_effect_tests) are never run here.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
what=all fast=0
for a in "$@"; do
  case $a in
    asan|tsan|all) what=$a ;;
    --fast) fast=1 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown argument '$a' (asan, tsan, all, --fast)" >&2; exit 2 ;;
  esac
done
bash "$root/scripts/install-deps.sh"
supp=$root/tests/sanitize
status=0

if [[ $what == asan || $what == all ]]; then
  b=$root/build-asan
  cmake -S "$root" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRIAXLAB_SANITIZE=ON -DTRIAXLAB_BUILD_RENDER=ON \
    -DTRIAXLAB_BUILD_GUI=OFF -DTRIAXLAB_BUILD_PYTHON=OFF >"$root/build-asan-configure.log" 2>&1 ||
    { cat "$root/build-asan-configure.log"; exit 1; }
  cmake --build "$b" -j "${JOBS:-$(nproc)}"
  exclude='HiddenEffect|hidden_effect|install_tree'
  ((fast)) && exclude="$exclude|Calibration\\.|BandFormation\\.|cli_diagnose_and_calibrate|cli_sweep_serial_resume_and_mpi|cli_run_seeds"
  echo "asan: ctest -E '$exclude'"
  start=$(date +%s)
  # The memory cap is ASan's own (one allocation, and the resident set, at most 6 GB): the
  # hostile corpus's ulimit -v, under which an ASan binary cannot start, is lifted for a
  # sanitized build by tests/CMakeLists.txt.
  ( cd "$b" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1:max_allocation_size_mb=6000:hard_rss_limit_mb=6000 \
      LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest -j "${JOBS:-$(nproc)}" -E "$exclude" --output-on-failure ) || status=1
  echo "asan: $(( $(date +%s) - start )) s, $( ((status)) && echo 'FAILED' || echo 'clean')"
fi

if [[ $what == tsan || $what == all ]]; then
  b=$root/build-tsan
  flags="-fsanitize=thread -fno-omit-frame-pointer -g"
  cmake -S "$root" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRIAXLAB_BUILD_GUI=ON -DTRIAXLAB_BUILD_PYTHON=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
    -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread >"$root/build-tsan-configure.log" 2>&1 ||
    { cat "$root/build-tsan-configure.log"; exit 1; }
  cmake --build "$b" -j "${JOBS:-$(nproc)}" --target triaxlab_gui_tests triaxlab_specimen_gui_tests triaxlab_compare_gui_tests triaxlab-cli
  started_xvfb=0
  if [ -z "${DISPLAY:-}" ]; then
    export DISPLAY=:97
    Xvfb :97 -screen 0 1600x1000x24 >/dev/null 2>&1 &
    xvfb=$! started_xvfb=1
    sleep 2
  fi
  # One engine thread and no OpenMP team: libgomp is not instrumented, so its barriers would
  # be reported as races; the hand-off between the engine thread and the window is what is tested.
  # No deadlock detector: Mesa's llvmpipe holds more locks at once than it can track (64).
  start=$(date +%s) tstatus=0
  ( cd "$b" && TSAN_OPTIONS="halt_on_error=1:detect_deadlocks=0:suppressions=$supp/tsan.supp" \
      TRIAXLAB_ENGINE_THREADS=1 OMP_NUM_THREADS=1 QT_QPA_PLATFORM=xcb \
      ctest -j 1 -R 'gui_runs_a_small_specimen|gui_opens_shears_and_saves_a_specimen|gui_compare_measuredOverlayOnLivePlots' \
      --output-on-failure ) || tstatus=1
  ((started_xvfb)) && kill "$xvfb" 2>/dev/null || true
  echo "tsan: $(( $(date +%s) - start )) s, $( ((tstatus)) && echo 'FAILED' || echo 'clean')"
  ((tstatus)) && status=1
fi
exit $status
