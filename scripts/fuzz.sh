#!/usr/bin/env bash
# Fuzzes the readers with libFuzzer (clang, with address and undefined-behaviour sanitizers):
# the config reader, `--set`, the lab CSV and Karlsruhe readers, the state, sweep and specimen
# readers (tests/fuzz). Each target starts from its corpus in tests/fuzz/corpus/<target> and
# runs for SECONDS; a finding (a crash, a sanitizer report, an exception other than the
# project's ConfigError, an input slower than 10 s or an allocation over 4 GiB) is saved in
# build-fuzz/findings/. The table of executions, coverage and findings goes to stdout and to
# build-fuzz/fuzz-report.md.
#
# usage (from anywhere): bash scripts/fuzz.sh [--seconds S] [--jobs J] [--update-corpus] [TARGET...]
#   --seconds S       time per target (default 600)
#   --jobs J          targets fuzzed at once (default 1; each uses one core)
#   --update-corpus   merge what the run found into tests/fuzz/corpus (the inputs that add coverage,
#                     smallest first, up to 1 MiB per target)
# CTest replays the committed corpora in an ordinary build (fuzz_corpus_<target>).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=600 jobs=1 update=0 targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --update-corpus) update=1; shift ;;
    -h|--help) sed -n 2,15p "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(config set lab_csv karlsruhe state sweep specimen)
((${#targets[@]})) || targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (one of: ${all[*]})" >&2; exit 2; }
done
[[ $seconds =~ ^[0-9]+$ && $seconds -ge 1 ]] || { echo "fuzz.sh: --seconds must be a positive whole number" >&2; exit 2; }
[[ $jobs =~ ^[0-9]+$ && $jobs -ge 1 ]] || { echo "fuzz.sh: --jobs must be a positive whole number" >&2; exit 2; }

bash "$root/scripts/install-deps.sh" clang-14 libclang-rt-14-dev libomp-14-dev
build=$root/build-fuzz
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRIAXLAB_FUZZ=ON \
  -DTRIAXLAB_BUILD_RENDER=ON -DTRIAXLAB_BUILD_GUI=OFF -DTRIAXLAB_BUILD_PYTHON=OFF >"$root/build-fuzz-configure.log" 2>&1 ||
  { cat "$root/build-fuzz-configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

mkdir -p "$build/findings"
for t in "${targets[@]}"; do rm -f "$build/findings/$t-"*; done   # this run's findings only
# ASan: no leak report (the readers keep static tables); stop at the first error.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
fuzz_one() {   # fuzz_one TARGET: fuzz it, then merge its new inputs
  local t=$1 work=$build/corpus/$1 log=$build/fuzz-$1.log
  mkdir -p "$work"
  "$build/tests/fuzz/fuzz_$t" "$work" "$root/tests/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=4096 -max_len=131072 -print_final_stats=1 -artifact_prefix="$build/findings/$t-" >"$log" 2>&1 || true
  if ((update)); then
    local merged=$build/merged/$t
    rm -rf "$merged" && mkdir -p "$merged"
    if ! "$build/tests/fuzz/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=4096 "$merged" "$root/tests/fuzz/corpus/$t" "$work" >>"$log" 2>&1; then
      echo "fuzz.sh: the corpus merge of $t failed (see $log); the corpus is left as it was" >&2
      return 0
    fi
    # Keep the seeds by their names and add the new inputs that brought coverage (libFuzzer
    # names them by their SHA-1), the smallest first, up to 1 MiB per target in the repository.
    declare -A known=()
    local f budget=$((1 << 20)) used
    for f in "$root/tests/fuzz/corpus/$t"/*; do known[$(sha1sum <"$f" | cut -c1-40)]=1; done
    used=$(du -sb "$root/tests/fuzz/corpus/$t" | cut -f1)
    while read -r size f; do
      [ -n "${known[$(basename "$f")]+x}" ] && continue
      ((used + size > budget)) && break
      cp "$f" "$root/tests/fuzz/corpus/$t/found-$(basename "$f" | cut -c1-16)"
      used=$((used + size))
    done < <(find "$merged" -type f -printf '%s %p\n' | sort -n)
  fi
}
running=0
for t in "${targets[@]}"; do
  echo "fuzzing $t for $seconds s ..."
  fuzz_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || true; running=$((running - 1)); fi
done
wait

report=$build/fuzz-report.md
{
  echo "| target | seconds | executions | per second | coverage (edges) | features | corpus | findings |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  for t in "${targets[@]}"; do
    log=$build/fuzz-$t.log
    [ -f "$log" ] || continue
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    line=$(grep -E '^#[0-9]+.*DONE.*corp: ' "$log" | tail -1 || true)   # no DONE line after a finding
    cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$line")
    ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$line")
    corp=$(sed -n 's/.*corp: \([0-9]*\).*/\1/p' <<<"$line")
    found=$(find "$build/findings" -name "$t-*" | wc -l)
    echo "| $t | $seconds | ${execs:-?} | ${rate:-?} | ${cov:-?} | ${ft:-?} | ${corp:-?} | $found |"
  done
} | tee "$report"
if find "$build/findings" -type f | grep -q .; then
  echo "findings (replay one with: build-fuzz/tests/fuzz/fuzz_TARGET FILE):"
  find "$build/findings" -type f
  exit 1
fi
