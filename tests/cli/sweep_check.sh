#!/usr/bin/env bash
# End to end: a small sweep run serially, killed halfway and resumed, and run under
# `mpirun -n 2`. The table must be identical in all three, the resumed run must not redo the
# finished cases, and E50 must follow a power law of G (R^2 > 0.95) for both rolling settings.
# usage: sweep_check.sh CLI SWEEP_FILE OUT_DIR MPI(ON|OFF) PLOTS(ON|OFF)
set -euo pipefail
cli=$1 sweep=$2 out=$3 mpi=$4 plots=$5
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
stored() { find "$1/cases" -name result.json 2>/dev/null | wc -l || true; }

# 1. Serial (threads over the cores).
"$cli" sweep "$sweep" --out "$out/serial" --quiet
rows=$(($(wc -l < "$out/serial/results.csv") - 1))
[ "$rows" -eq 6 ] || fail "results.csv has $rows rows, expected 6 (6 cases x 1 pressure)"
head -1 "$out/serial/results.csv" | grep -q '^case,config_hash,contact.rolling,material.shear_modulus_Pa,sigma3_kPa,status' \
  || fail "unexpected header: $(head -1 "$out/serial/results.csv")"
grep -q ',failed,' "$out/serial/results.csv" && fail "a case failed"
python3 - "$out/serial/relations.json" <<'PY'
import json, sys
rel = json.load(open(sys.argv[1]))
fits = [f for r in rel if r["name"] == "E50_vs_G" for f in r["fits"]]
assert len(fits) == 2, f"expected one fit per rolling setting, got {len(fits)}"
for f in fits:
    assert f["valid"] and f["points"] == 3, f
    assert f["r2"] > 0.95, f"R^2 {f['r2']} for {f['family']}"
    assert 0.1 < f["b"] < 0.9, f"exponent {f['b']} for {f['family']} is not a stiffening power law"
print("fits:", [(f["family"], round(f["b"], 3), round(f["r2"], 4)) for f in fits])
PY
if [ "$plots" = ON ]; then
  for p in E50_vs_G q_by_G_200kPa; do
    [ -s "$out/serial/plots/$p.png" ] || fail "plot $p.png missing"
  done
fi

# 2. Killed after two cases, then resumed: the finished cases are not run again.
"$cli" sweep "$sweep" --out "$out/resume" --cores 1 --quiet --no-plots &
pid=$!
for _ in $(seq 1 600); do
  done_now=$(stored "$out/resume")
  [ "$done_now" -ge 2 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
kill -KILL $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
before=$(stored "$out/resume")
[ "$before" -ge 2 ] && [ "$before" -lt 6 ] || fail "$before cases stored when the run was killed (expected 2..5)"
sums_before=$(cd "$out/resume/cases" && md5sum */result.json | sort)
# Without --resume the folder of a sweep is refused, and nothing in it changes.
set +e
msg=$("$cli" sweep "$sweep" --out "$out/resume" --no-plots 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] || fail "a second sweep into a sweep folder without --resume exited $rc, expected 2: $msg"
echo "$msg" | grep -q -- "--resume" || fail "the refusal does not say --resume: $msg"
[ "$(cd "$out/resume/cases" && md5sum */result.json | sort)" = "$sums_before" ] || fail "the refused sweep changed the stored cases"
log=$("$cli" sweep "$sweep" --out "$out/resume" --resume --no-plots 2>&1)
echo "$log" | grep -q "$before already done" || fail "the restart did not skip the $before finished cases: $log"
echo "$log" | grep -q "$((6 - before)) to run" || fail "the restart did not run the other $((6 - before)): $log"
sums_after=$(cd "$out/resume/cases" && md5sum */result.json | sort | grep -F -f <(echo "$sums_before" | awk '{print $2}'))
[ "$sums_before" = "$sums_after" ] || fail "finished cases were rewritten by the restart"
cmp "$out/serial/results.csv" "$out/resume/results.csv" || fail "resumed table differs from the serial one"
echo "resume: $before cases kept, $((6 - before)) run after the restart"

# 2b. A damaged stored case (a torn summary) is run again, not used; the table comes out whole.
victim=$(ls "$out/resume/cases" | head -1)
truncate -s 100 "$out/resume/cases/$victim/summary.json"
log=$("$cli" sweep "$sweep" --out "$out/resume" --resume --no-plots 2>&1)
echo "$log" | grep -q "5 already done" || fail "the damaged case was counted as done: $log"
cmp "$out/serial/results.csv" "$out/resume/results.csv" || fail "the table after re-running the damaged case differs"
echo "damaged case: detected and run again"

# 2c. Another sweep into this folder is refused (with or without --resume); its table stays.
table=$(md5sum < "$out/resume/results.csv")
for flag in "" --resume; do
  set +e
  msg=$("$cli" sweep "$(dirname "$sweep")/sweep_failing.json" --out "$out/resume" $flag --no-plots 2>&1); rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "another sweep into a sweep folder ($flag) exited $rc, expected 2: $msg"
  echo "$msg" | grep -q "another sweep" || fail "the refusal does not name the other sweep: $msg"
done
[ "$(md5sum < "$out/resume/results.csv")" = "$table" ] || fail "a refused sweep changed results.csv"
echo "another sweep: refused, the folder unchanged"

# 3. A case that fails is reported, the other finishes, the exit code says so.
failing=$(dirname "$sweep")/sweep_failing.json
set +e
"$cli" sweep "$failing" --out "$out/failing" --quiet --no-plots 2> "$out/failing.log"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "a sweep with a failed case exited $rc, expected 1"
grep -q ',failed,' "$out/failing/results.csv" || fail "the failed case is not in the table as failed"
grep -q ',finished,' "$out/failing/results.csv" || fail "the good case did not finish"
echo "failing case: reported, the other finished"

# 4. MPI: two ranks, the same table to the last digit.
if [ "$mpi" = ON ]; then
  command -v mpirun > /dev/null || fail "triaxlab-cli was built with MPI but mpirun is not installed (openmpi-bin)"
  mpirun --allow-run-as-root --oversubscribe -n 2 "$cli" sweep "$sweep" --out "$out/mpi" --no-plots > "$out/mpi.log" 2>&1 \
    || { cat "$out/mpi.log"; fail "mpirun sweep failed"; }
  grep -q "over 2 MPI ranks" "$out/mpi.log" || fail "the sweep did not run over 2 ranks: $(cat "$out/mpi.log")"
  grep -q "on rank 1" "$out/mpi.log" || fail "rank 1 ran no case"
  cmp "$out/serial/results.csv" "$out/mpi/results.csv" || fail "MPI table differs from the serial one"
  echo "mpi: identical table from 2 ranks"
else
  echo "mpi: not built with MPI, part skipped"
fi
echo "sweep checks passed"
