#!/usr/bin/env bash
# Hostile inputs and interruptions for triaxlab-cli: every bad input must be refused with exit
# code 2 (1 for a run that fails at runtime: a full disk, an interrupted write) and a message
# naming the file (line, field, option), never a crash, a hang, a silent acceptance or the loss
# of earlier results.
#
# usage: hostile_check.sh CLI SOURCE_DIR OUT_DIR [fast|full]
#   fast: the quick refusals and a few runs (CTest, < 120 s on 2 cores); full: everything.
# Every input is built in OUT_DIR at run time. Exit code 0 when every case passed, 1 otherwise.
#
# A case is: a name, the command, the expected exit code (a regex: 2, 1|2, ...), a regex the
# stderr must match, a timeout, and for the "loss" cases a check of the earlier results
# (md5sum unchanged, or the folder says INCOMPLETE).
set -u
if [ $# -lt 3 ]; then
  echo "usage: $0 CLI SOURCE_DIR OUT_DIR [fast|full]" >&2
  exit 2
fi
CLI=$(realpath "$1")
SRC=$(realpath "$2")
OUT=$3
MODE=${4:-full}
case "$MODE" in fast | full) ;; *) echo "mode must be fast or full, not '$MODE'" >&2; exit 2 ;; esac
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[ -x "$CLI" ] || { echo "not an executable: $CLI" >&2; exit 2; }
rm -rf "$OUT"
mkdir -p "$OUT"
OUT=$(realpath "$OUT")
D=$OUT/data      # inputs
W=$OUT/work      # output folders of the cases
L=$OUT/cases     # one folder per case: commands, exit codes, stdout, stderr, problems
mkdir -p "$D" "$W" "$L"
export LC_ALL=C
# Every call runs under a memory cap: a reader that believes a declared size must not take
# the machine down with it (it gets bad_alloc instead, which the corpus reports).
# A CLI built with AddressSanitizer cannot start under it (its shadow memory is reserved up
# front): a sanitized build's CTest sets HOSTILE_MEM_KB=unlimited (tests/CMakeLists.txt), and
# scripts/sanitize.sh caps the memory through ASAN_OPTIONS instead. HOSTILE_TIME_SCALE (an integer, default 1) stretches the time limit of
# each call of the CLI (not the waits of the interruption scenarios) for a sanitized CLI, which
# runs several times slower.
MEM_KB=${HOSTILE_MEM_KB:-6000000}
TIME_SCALE=${HOSTILE_TIME_SCALE:-1}
[[ "$TIME_SCALE" =~ ^[1-9][0-9]*$ ]] || { echo "HOSTILE_TIME_SCALE must be a positive integer, not '$TIME_SCALE'" >&2; exit 2; }
START=$(date +%s)
CLI_SUM=$(md5sum <"$CLI")

# ---------------------------------------------------------------------------------------------
# Framework
# ---------------------------------------------------------------------------------------------
NCASES=0
declare -A CAT_N CAT_P
declare -a CAT_ORDER=() FAILED=()
SKIPPED=0

selected() { [ "$MODE" = full ] || [ "$1" = fast ]; }

# The variants of a group (badcfg, setc, opt, meas, stc, swc) run in the fast subset only when
# listed here; every other case says its tier itself.
declare -A FAST_VARIANTS
for n in \
  trailing_comma missing_brace nan_literal empty garbage deep100 deep100000 huge17M dup_top dup_nested \
  dup_escaped dotted_top unknown_nested renamed_field type_string_number type_section_number \
  type_list_scalar empty_list type_int_fraction type_choice_case top_array range_friction_neg \
  range_seed_2pow64 overflow_seed_1e999 range_confining_1e300 range_void_count range_sieve_descending \
  no_equals empty_path unknown_path section_as_path bad_value nan_value overflow_value renamed_path \
  list_as_scalar bool_as_number json_pointer_path second_bad_of_two \
  run_cores_negative run_seeds_65 run_color_by_unknown run_unknown_option unknown_subcommand \
  band_cutoff_zero band_cutoff_nan band_margin_negative diagnose_max_eval_zero diagnose_effects_misspelt \
  diagnose_params_unknown calibrate_hold_out_absent calibrate_hold_out_all calibrate_add_misspelt \
  calibrate_max_eval_negative snapshot_size_zero snapshot_size_huge snapshot_size_garbage \
  snapshot_color_unknown snapshot_view_unknown animate_fps_zero animate_no_frames \
  animate_out_missing_folder bench_sizes_zero bench_sizes_1e9 bench_threads_zero synth_noise_negative \
  synth_noise_nan plot_size_garbage plot_huge_seed_in_name plot_damaged_csv sweep_report_not_sweep \
  measured_no_files \
  no_header missing_column unit_q_psi duplicate_column two_sigma3 missing_sigma3 sigma3__100 sigma3_nan \
  e0_abc cell_nan cell_text cell_extra_value too_few_rows unloading q_negative mixed_delimiters \
  rows_1e6 wide_header size_70M two_q_columns sigma3_column_varies \
  zero_spheres nan_position zero_radius no_radius no_field_data declared_1e12 not_xml truncated dir \
  laughs withmem_particles \
  unknown_key missing_base base_missing base_invalid vary_unknown_field vary_values_scalar \
  vary_invalid_case range_count_zero range_count_1e12 range_count_huge_int two_huge_axes one_huge_axis \
  sample_count_zero sample_count_text sample_method_unknown name_number outputs_number relation_number \
  relation_family_not_varied confining_negative set_unknown overflow_number duplicate_key; do
  FAST_VARIANTS[$n]=1
done
tier_of() { [ -n "${FAST_VARIANTS[$1]+x}" ] && echo fast || echo full; }

quote() {
  local s
  s=$(printf '%q ' "$@")
  s=${s% }
  printf '%s' "${s//$OUT/\$OUT}"
}

# Inside a case (a subshell): the problems go to $C/problems as "kind|call|message".
problem() { echo "$1|${CALL:-0}|$2" >>"$C/problems"; }

# Crash and hang detection of the last call.
judge_call() {
  local rc=$1 err=$2
  CALL_BAD=1 CALL_SILENT=0
  if [ "$rc" = 124 -o "$rc" = 137 ] && [ "${WORKS_IF_ACCEPTED:-0}" = 1 ]; then CALL_BAD=0; fi
  if [ "$rc" = 126 ] || [ "$rc" = 127 ]; then
    problem setup "the CLI could not be started (exit code $rc): was it being rebuilt? re-run the corpus"
  elif [ "$rc" = 124 -o "$rc" = 137 ] && [ "${WORKS_IF_ACCEPTED:-0}" = 1 ]; then
    CALL_SILENT=1
    problem silent "not refused: it started the simulations (stopped after ${TMO:-20} s)"
  elif [ "$rc" = 124 ] || [ "$rc" = 137 -a "${EXPECT_KILL:-0}" = 0 ]; then
    problem hang "no answer within the timeout (exit code $rc)"
  elif [ "$rc" = 134 ] || [ "$rc" = 136 ] || [ "$rc" = 139 ] || [ "$rc" = 135 ] ||
    grep -Eq 'terminate called|Segmentation|Aborted|core dumped|Floating point exception' "$err"; then
    problem crash "crashed (exit code $rc)"
  elif grep -Eq '^==[0-9]+==ERROR: (Address|Leak|Thread)Sanitizer|: runtime error: ' "$err"; then
    problem crash "a sanitizer reported an error (exit code $rc)"
  elif grep -Eq 'std::|json\.exception\.(type_error|out_of_range|invalid_iterator|other_error)|basic_string|what\(\): |\<sto(i|l|ll|ul|ull|f|d|ld)\>' "$err"; then
    problem internal "a library exception leaked to the user (exit code $rc)"
  else
    CALL_BAD=0
  fi
}

# cli TIMEOUT ARGS...: one call of the CLI, stdin closed; RC, ERR, OUTF are its results.
cli() {
  local t=$1
  shift
  CALL=$((${CALL:-0} + 1))
  echo "$(quote "$CLI" "$@")" >"$C/cmd.$CALL"
  OUTF=$C/out.$CALL ERR=$C/err.$CALL
  (ulimit -v "$MEM_KB"; exec timeout -k 5 "$((t * TIME_SCALE))" "$CLI" "$@") </dev/null >"$OUTF" 2>"$ERR"
  RC=$?
  echo "$RC" >"$C/rc.$CALL"
  judge_call "$RC" "$ERR"
}

# cli_bg ARGS...: the CLI in the background with default signal handling (a non-interactive
# shell would start it with SIGINT ignored); PID is its process id. bg_wait collects it.
cli_bg() {
  CALL=$((${CALL:-0} + 1))
  echo "$(quote "$CLI" "$@") &" >"$C/cmd.$CALL"
  OUTF=$C/out.$CALL ERR=$C/err.$CALL
  (ulimit -v "$MEM_KB"; exec env --default-signal=INT,TERM,HUP,PIPE "$CLI" "$@") </dev/null >"$OUTF" 2>"$ERR" &
  PID=$!
}
# bg_wait SECONDS: waits for $PID at most that long (then kills it: a hang).
bg_wait() {
  local limit=$1 waited=0
  while kill -0 "$PID" 2>/dev/null && [ "$waited" -lt $((limit * TIME_SCALE * 10)) ]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  if kill -0 "$PID" 2>/dev/null; then
    kill -KILL "$PID" 2>/dev/null
    wait "$PID" 2>/dev/null
    RC=124
  else
    wait "$PID"
    RC=$?
  fi
  echo "$RC" >"$C/rc.$CALL"
  judge_call "$RC" "$ERR"
}

want_rc() {
  if ! [[ "$RC" =~ ^($1)$ ]]; then
    if [ "$RC" = 0 ]; then problem silent "exit code 0, expected $1"; CALL_SILENT=1
    elif [ "$RC" = 124 ]; then :   # the hang is reported
    else problem wrong-code "exit code $RC, expected $1"
    fi
  fi
}
want_err() {   # (not checked after a crash, hang, leaked exception or silent success)
  [ -z "$1" ] || [ "${CALL_BAD:-0}" = 1 ] || [ "${CALL_SILENT:-0}" = 1 ] && return 0
  grep -Eq -- "$1" "$ERR" || problem vague "stderr does not match /$1/"
}
# want KIND MESSAGE COMMAND...: a problem of that kind unless the command succeeds.
want() {
  local kind=$1 msg=$2
  shift 2
  "$@" >/dev/null 2>&1 || problem "$kind" "$msg"
}

begin_case() {
  T0=$(date +%s%N)
  NCASES=$((NCASES + 1))
  CAT=$1 NAME=$2
  C=$L/$(printf '%03d' "$NCASES")-$CAT-$NAME
  mkdir -p "$C"
  : >"$C/problems"
  [ -n "${CAT_N[$CAT]+x}" ] || { CAT_ORDER+=("$CAT"); CAT_N[$CAT]=0; CAT_P[$CAT]=0; }
  CAT_N[$CAT]=$((CAT_N[$CAT] + 1))
}
end_case() {
  echo $((($(date +%s%N) - T0) / 1000000)) >"$C/ms"
  if [ -s "$C/problems" ]; then
    FAILED+=("$C")
    printf 'FAIL %-10s %s\n' "$CAT" "$NAME"
  else
    CAT_P[$CAT]=$((CAT_P[$CAT] + 1))
    [ "${VERBOSE:-0}" = 1 ] && printf 'ok   %-10s %s\n' "$CAT" "$NAME"
  fi
  return 0
}

# tc CATEGORY NAME TIER EXPECTED_RC STDERR_REGEX ARGS...
# Environment for one case: TMO (timeout, s, default 20), PREP (bash run before, in the case's
# shell), CHECK (bash run after: it calls want ... for the before/after checks).
tc() {
  local cat=$1 name=$2 tier=$3 exp=$4 re=$5
  shift 5
  selected "$tier" || return 0
  begin_case "$cat" "$name"
  (
    CALL=0
    if [ -n "${PREP:-}" ]; then eval "$PREP" >"$C/prep.log" 2>&1 || { problem setup "setup failed: $(tail -2 "$C/prep.log")"; exit; }; fi
    cli "${TMO:-20}" "$@"
    want_rc "$exp"
    want_err "$re"
    if [ -n "${CHECK:-}" ]; then eval "$CHECK"; fi
  )
  end_case
}

# sc CATEGORY NAME TIER FUNCTION: a scenario written as a bash function (cli, cli_bg, want_*).
sc() {
  local cat=$1 name=$2 tier=$3 fn=$4
  selected "$tier" || return 0
  begin_case "$cat" "$name"
  (CALL=0; "$fn")
  end_case
}

skip_case() { SKIPPED=$((SKIPPED + 1)); echo "skip $1: $2"; }

md5_of() { (cd "$1" && find . -type f ! -name '.triaxlab-write-check*' -print0 | sort -z | xargs -0 -r md5sum); }
# snapshot_dir DIR NAME / same_dir DIR NAME: md5 sums of every file before and after.
snapshot_dir() { md5_of "$1" >"$C/before.$2"; }
same_dir() { md5_of "$1" >"$C/after.$2"; cmp -s "$C/before.$2" "$C/after.$2"; }
json_ok() { python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$1"; }
is_chardev() { [ -c "$1" ]; }
mk() { cat >"$D/$1"; }          # mk NAME <<'EOF' ... EOF: an input file
mkdev() { mknod "$1" c 1 "$2" 2>/dev/null; }   # private copies of /dev/full (7) and /dev/null (3)

# ---------------------------------------------------------------------------------------------
# Inputs shared by the cases
# ---------------------------------------------------------------------------------------------
# A 432-sphere config that runs in about a second (fixed preparation friction, 0.5 % strain).
mk tiny.json <<'EOF'
{
  "name": "tiny",
  "grain_size": {"upscaling": 14},
  "protocol": {
    "confining_kPa": [100],
    "final_axial_strain_pct": 0.5,
    "preparation": "friction"
  }
}
EOF
mk tiny_b.json <<'EOF'
{
  "name": "tiny-b",
  "grain_size": {"upscaling": 14},
  "material": {"friction": 0.4},
  "protocol": {"confining_kPa": [100], "final_axial_strain_pct": 0.5, "preparation": "friction"}
}
EOF
# A run of some seconds, to be interrupted.
mk slow.json <<'EOF'
{
  "name": "slow",
  "grain_size": {"upscaling": 10},
  "protocol": {"confining_kPa": [100, 200], "final_axial_strain_pct": 20, "preparation": "friction"}
}
EOF
# Sweeps of 4 tiny cases (A) and of other values (B).
mk sweep_a.json <<'EOF'
{
  "name": "hostile-a",
  "base": "tiny.json",
  "confining_kPa": [100],
  "vary": [{"param": "material.friction", "values": [0.2, 0.3, 0.4, 0.5]}]
}
EOF
mk sweep_b.json <<'EOF'
{
  "name": "hostile-b",
  "base": "tiny.json",
  "confining_kPa": [100],
  "vary": [{"param": "material.friction", "values": [0.25, 0.35]}]
}
EOF
# Lab CSVs that read: a dense sand at 100 kPa, rows every 0.05 % (good) or 0.5 % (coarse).
python3 - "$D/good.csv" "$D/coarse.csv" <<'EOF'
import sys, math
for path, step, rows in ((sys.argv[1], 0.05, 201), (sys.argv[2], 0.5, 21)):
    with open(path, "w") as f:
        f.write("# name: good\n# sigma3_kPa: 100\n# e0: 0.75\neps_a_pct,q_kPa,eps_v_pct\n")
        for i in range(rows):
            ea = step * i
            f.write(f"{ea:.3f},{250 * (1 - math.exp(-ea)):.3f},{0.1 * ea - 0.02 * ea * ea:.4f}\n")
EOF
mkdir -p "$D/ka"
cp "$SRC/resources/data/karlsruhe-fine-sand/TMD17.dat" "$SRC/resources/data/karlsruhe-fine-sand/tests.csv" "$D/ka/"
mkdir -p "$D/adir" "$OUT/dev"
mkfifo "$D/fifo"
python3 -c 'import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind(sys.argv[1])' "$D/socket" 2>/dev/null || true
ln -s loop_b "$D/loop_a"
ln -s loop_a "$D/loop_b"
ln -s "$D/no-such-target.json" "$D/dangling.json"
DEVFULL=$OUT/dev/full DEVNULL=$OUT/dev/null
HAVE_DEV=1
mkdev "$DEVFULL" 7 && mkdev "$DEVNULL" 3 || HAVE_DEV=0
# Disk-full cases mount a small tmpfs in a private mount namespace.
HAVE_TMPFS=0
mkdir -p "$OUT/mnt-probe"
if unshare -m sh -c "mount -t tmpfs -o size=64k tmpfs '$OUT/mnt-probe'" 2>/dev/null; then HAVE_TMPFS=1; fi
rmdir "$OUT/mnt-probe"

# A run folder to damage, protect and read states from (about a second).
echo "setup: a tiny run (run0) ..."
"$CLI" run "$D/tiny.json" --out "$W/run0" --quiet --cores 2 >"$OUT/setup-run0.log" 2>&1 ||
  { echo "setup failed: the tiny run does not run (see $OUT/setup-run0.log)" >&2; exit 1; }
STATE=$W/run0/test_100kPa_particles.vtp
# A synthetic measurement set, for the cases that need one.
"$CLI" synth "$D/tiny.json" --noise 1 --out "$W/synth0" --cores 2 >"$OUT/setup-synth0.log" 2>&1 ||
  { echo "setup failed: synth (see $OUT/setup-synth0.log)" >&2; exit 1; }
SYNTH_CSV=$(ls "$W"/synth0/*.csv | head -1)
# A finished sweep (4 cases): the reference table of the resume cases.
echo "setup: a tiny sweep (sweep0) ..."
"$CLI" sweep "$D/sweep_a.json" --out "$W/sweep0" --quiet --no-plots >"$OUT/setup-sweep0.log" 2>&1 ||
  { echo "setup failed: the tiny sweep does not run (see $OUT/setup-sweep0.log)" >&2; exit 1; }
# A CLI built without the GUI (scripts/sanitize.sh asan) has no `plot`: its cases are skipped.
HAVE_PLOTS=1
"$CLI" plot "$W/run0" --out "$OUT/plot-probe" --size garbage 2>&1 | grep -q 'built without the Qt plots' && HAVE_PLOTS=0
echo "setup done in $(($(date +%s) - START)) s"

T=$D/tiny.json
MEAS=$D/good.csv
cd "$W"   # default outputs (snapshot.png, .triaxlab-cache, ...) of the cases land here

# ---------------------------------------------------------------------------------------------
# 1. Configs: malformed JSON, duplicate and dotted keys, unknown fields, wrong types, ranges,
#    special numbers, files that are not files.
# ---------------------------------------------------------------------------------------------
cfg() { printf '%s' "$2" >"$D/$1"; }   # cfg NAME TEXT (the text's newlines give the lines)
# check: the error names the file and the line of the fault (or the one where it is detected).
badcfg() { local name=$1 re=$2; tc config "$name" "$(tier_of "$name")" 2 "$re" check "$D/$name.json"; }

cfg trailing_comma.json '{
  "name": "tiny",
  "grain_size": {"upscaling": 14},
  "protocol": {
    "confining_kPa": [100],
    "final_axial_strain_pct": 0.5,
  }
}'
badcfg trailing_comma 'trailing_comma\.json:(6|7):'
cfg missing_comma.json '{
  "name": "tiny"
  "grain_size": {"upscaling": 14}
}'
badcfg missing_comma 'missing_comma\.json:(2|3):'
cfg unquoted_key.json '{
  "name": "tiny",
  grain_size: {"upscaling": 14}
}'
badcfg unquoted_key 'unquoted_key\.json:3:'
cfg single_quotes.json "{
  'name': 'tiny'
}"
badcfg single_quotes 'single_quotes\.json:2:'
cfg line_comment.json '{
  "name": "tiny", // the name
  "grain_size": {"upscaling": 14}
}'
badcfg line_comment 'line_comment\.json:2:'
cfg block_comment.json '{
  "name": "tiny",
  "grain_size": {"upscaling": 14},
  /* a comment */
  "protocol": {}
}'
badcfg block_comment 'block_comment\.json:4:'
cfg unterminated_string.json '{
  "name": "tiny,
  "grain_size": {"upscaling": 14}
}'
badcfg unterminated_string 'unterminated_string\.json:(2|3):'
cfg missing_brace.json '{
  "name": "tiny",
  "grain_size": {"upscaling": 14},
  "protocol": {"confining_kPa": [100]}
'
badcfg missing_brace 'missing_brace\.json:[45]:'
cfg extra_brace.json '{
  "name": "tiny"
}
}'
badcfg extra_brace 'extra_brace\.json:4:'
cfg trailing_garbage.json '{
  "name": "tiny"
}
xyz'
badcfg trailing_garbage 'trailing_garbage\.json:4:'
cfg nan_literal.json '{
  "name": "tiny",
  "material": {"friction": NaN}
}'
badcfg nan_literal 'nan_literal\.json:3:'
cfg infinity_literal.json '{
  "name": "tiny",
  "material": {"friction": Infinity}
}'
badcfg infinity_literal 'infinity_literal\.json:3:'
cfg hex_number.json '{
  "specimen": {"seed": 0x10}
}'
badcfg hex_number 'hex_number\.json:2:'
cfg leading_zero.json '{
  "specimen": {"seed": 012}
}'
badcfg leading_zero 'leading_zero\.json:2:'
cfg plus_sign.json '{
  "material": {"friction": +0.3}
}'
badcfg plus_sign 'plus_sign\.json:2:'
cfg bare_fraction.json '{
  "material": {"friction": .3}
}'
badcfg bare_fraction 'bare_fraction\.json:2:'
printf '{\n  "name": "ti\tny"\n}\n' >"$D/control_char.json"
badcfg control_char 'control_char\.json:2:'
head -c 50 "$T" >"$D/truncated.json"
badcfg truncated 'truncated\.json:[0-9]+:'
cfg two_documents.json '{"name": "a"}
{"name": "b"}'
badcfg two_documents 'two_documents\.json:2:'
printf '{\n  "name": "\xff\xfe"\n}\n' >"$D/bad_utf8.json"
badcfg bad_utf8 'bad_utf8\.json:2:'
python3 -c 'import sys; open(sys.argv[1],"wb").write(open(sys.argv[2],"rb").read().decode().encode("utf-16"))' "$D/utf16.json" "$T"
badcfg utf16 'utf16\.json:1:'
printf '{\n  "name": "tiny"\x00,\n  "grain_size": {}\n}\n' >"$D/nul_byte.json"
badcfg nul_byte 'nul_byte\.json:2:'
: >"$D/empty.json"
badcfg empty 'empty\.json:1:'
printf '   \n\n\t\n' >"$D/whitespace.json"
badcfg whitespace 'whitespace\.json:[0-9]+:'
python3 -c 'import random,sys; r=random.Random(3); open(sys.argv[1],"wb").write(bytes(r.randrange(256) for _ in range(4096)))' "$D/garbage.json"
badcfg garbage 'garbage\.json:[0-9]+:'
python3 -c 'import sys; open(sys.argv[1],"w").write("{\"a\":\n" + "{\"a\":" * 99 + "1" + "}" * 100 + "\n")' "$D/deep100.json"
badcfg deep100 'deep100\.json:[0-9]+:.*(deep|nest)'
python3 -c 'import sys; open(sys.argv[1],"w").write("[" * 100000 + "]" * 100000)' "$D/deep100000.json"
badcfg deep100000 'deep100000\.json:[0-9]+:.*(deep|nest)'
python3 -c 'import sys; open(sys.argv[1],"w").write("{\"a\":" * 100000)' "$D/deep_unclosed.json"
badcfg deep_unclosed 'deep_unclosed\.json:[0-9]+:'
python3 -c 'import sys; open(sys.argv[1],"w").write("{\"description\": \"" + "x" * (17 << 20) + "\"}")' "$D/huge17M.json"
TMO=30 badcfg huge17M 'huge17M\.json.*MiB'
selected full && python3 -c 'import sys; open(sys.argv[1],"w").write("{\"name\": \"big\", \"description\": \"" + "x" * (15 << 20) + "\", \"grain_size\": {\"upscaling\": 14}, \"protocol\": {\"preparation\": \"friction\"}}")' "$D/big15M.json"
TMO=30 tc config big15M_is_read full 0 '' check "$D/big15M.json"
tc config directory fast 2 'adir' check "$D/adir"
tc config dev_zero fast 2 '/dev/zero' check /dev/zero
tc config dev_null full 2 '/dev/null' check /dev/null
TMO=10 tc config fifo fast 2 'fifo.*(FIFO|not a regular)' check "$D/fifo"
[ -S "$D/socket" ] && tc config socket full 2 'socket' check "$D/socket"
tc config missing_file fast 2 'no-such\.json' check "$D/no-such.json"
tc config symlink_loop full 2 'loop_a' check "$D/loop_a"
tc config dangling_symlink full 2 'dangling\.json' check "$D/dangling.json"
tc config trailing_slash full 2 'tiny\.json/' check "$T/"
tc config proc_self_mem full 2 'mem' check /proc/self/mem
tc config proc_status full 2 'status' check /proc/self/status
cfg top_array.json '[{"name": "tiny"}]'
badcfg top_array 'top_array\.json:1:.*object'
cfg top_string.json '"tiny"'
badcfg top_string 'top_string\.json:1:.*object'
cfg top_number.json '5'
badcfg top_number 'top_number\.json:1:.*object'
cfg top_null.json 'null'
badcfg top_null 'top_null\.json:1:.*object'
cfg top_true.json 'true'
badcfg top_true 'top_true\.json:1:.*object'

# Duplicate and dotted keys.
cfg dup_top.json '{
  "name": "tiny",
  "name": "other",
  "grain_size": {"upscaling": 14}
}'
badcfg dup_top 'dup_top\.json:3:.*name.*twice'
cfg dup_nested.json '{
  "material": {
    "friction": 0.3,
    "friction": 0.5
  }
}'
badcfg dup_nested 'dup_nested\.json:4:.*friction.*twice'
cfg dup_section.json '{
  "material": {"friction": 0.3},
  "grain_size": {"upscaling": 14},
  "material": {"density_kg_m3": 2650}
}'
badcfg dup_section 'dup_section\.json:4:.*material.*twice'
cfg dup_escaped.json '{
  "material": {"friction": 0.3},
  "materi\u0061l": {"friction": 0.9}
}'
badcfg dup_escaped 'dup_escaped\.json:3:.*twice'
cfg dotted_top.json '{
  "name": "tiny",
  "material.friction": 0.5
}'
badcfg dotted_top 'dotted_top\.json:3:.*material\.friction'
cfg dotted_nested.json '{
  "protocol": {
    "confining.kPa": [100]
  }
}'
badcfg dotted_nested 'dotted_nested\.json:3:.*confining\.kPa'
cfg empty_key.json '{
  "name": "tiny",
  "": 5
}'
badcfg empty_key 'empty_key\.json:3:'

# Unknown and renamed fields.
cfg unknown_top.json '{
  "name": "tiny",
  "frobnicate": 1
}'
badcfg unknown_top 'unknown_top\.json:3:.*frobnicate'
cfg unknown_nested.json '{
  "name": "tiny",
  "material": {
    "frictoin": 0.3
  }
}'
badcfg unknown_nested 'unknown_nested\.json:4:.*material\.frictoin'
cfg unknown_case.json '{
  "Material": {"friction": 0.3}
}'
badcfg unknown_case 'unknown_case\.json:2:.*Material'
cfg unknown_units.json '{
  "protocol": {
    "confining_kpa": [100]
  }
}'
badcfg unknown_units 'unknown_units\.json:3:.*confining_kpa'
cfg unknown_deeper.json '{
  "material": {
    "friction": {"value": 0.3}
  }
}'
badcfg unknown_deeper 'unknown_deeper\.json:3:.*material\.friction'
cfg renamed_field.json '{
  "protocol": {
    "consolidation_friction": 0.3
  }
}'
badcfg renamed_field 'renamed_field\.json:3:.*consolidation_friction.*preparation_friction'

# Wrong types.
cfg type_name.json '{
  "name": 5
}'
badcfg type_name 'type_name\.json:2:.*name'
cfg type_string_number.json '{
  "material": {
    "friction": "0.5"
  }
}'
badcfg type_string_number 'type_string_number\.json:3:.*material\.friction'
cfg type_section_number.json '{
  "name": "tiny",
  "material": 5
}'
badcfg type_section_number 'type_section_number\.json:3:.*material'
cfg type_section_list.json '{
  "name": "tiny",
  "material": [0.3]
}'
badcfg type_section_list 'type_section_list\.json:3:.*material'
cfg type_list_scalar.json '{
  "protocol": {
    "confining_kPa": 100
  }
}'
badcfg type_list_scalar 'type_list_scalar\.json:3:.*confining_kPa'
cfg type_list_strings.json '{
  "protocol": {
    "confining_kPa": ["100"]
  }
}'
badcfg type_list_strings 'type_list_strings\.json:3:.*confining_kPa'
cfg type_list_nested.json '{
  "protocol": {
    "confining_kPa": [[100]]
  }
}'
badcfg type_list_nested 'type_list_nested\.json:3:.*confining_kPa'
cfg empty_list.json '{
  "protocol": {
    "confining_kPa": []
  }
}'
badcfg empty_list 'empty_list\.json:3:.*confining_kPa'
cfg type_bool_string.json '{
  "output": {
    "write_vtk": "yes"
  }
}'
badcfg type_bool_string 'type_bool_string\.json:3:.*write_vtk'
cfg type_int_fraction.json '{
  "specimen": {
    "seed": 1.5
  }
}'
badcfg type_int_fraction 'type_int_fraction\.json:3:.*seed'
cfg type_int_string.json '{
  "specimen": {
    "seed": "1"
  }
}'
badcfg type_int_string 'type_int_string\.json:3:.*seed'
cfg type_choice_number.json '{
  "boundary": {
    "lateral": 3
  }
}'
badcfg type_choice_number 'type_choice_number\.json:3:.*lateral'
cfg type_choice_case.json '{
  "contact": {
    "rolling": "Blocked"
  }
}'
badcfg type_choice_case 'type_choice_case\.json:3:.*rolling'
cfg type_null.json '{
  "material": {
    "friction": null
  }
}'
badcfg type_null 'type_null\.json:3:.*friction'
cfg type_true.json '{
  "material": {
    "friction": true
  }
}'
badcfg type_true 'type_true\.json:3:.*friction'
cfg type_empty_object.json '{
  "material": {
    "friction": {}
  }
}'
badcfg type_empty_object 'type_empty_object\.json:3:.*friction'
cfg type_list_as_text.json '{
  "grain_size": {
    "sieve_mm": "0.1,0.2"
  }
}'
badcfg type_list_as_text 'type_list_as_text\.json:3:.*sieve_mm'

# Out of range and special numbers.
rng() {   # rng NAME SECTION FIELD VALUE: one field of a section, on line 3
  cfg "$1.json" "{
  \"$2\": {
    \"$3\": $4
  }
}"
  badcfg "$1" "$1\\.json:3:.*$2\\.$3"
}
rng range_friction_neg material friction -1
rng range_friction_big material friction 11
rng range_friction_1e300 material friction 1e300
rng range_density_1e300 material density_kg_m3 1e300
rng range_poisson_half material poisson_ratio 0.5
rng range_upscaling_zero grain_size upscaling 0
rng range_diameter_negzero specimen diameter_mm -0
rng range_porosity_negzero specimen porosity -0.0
rng range_seed_neg specimen seed -1
rng range_seed_1e20 specimen seed 1e20
rng range_seed_2pow64 specimen seed 18446744073709551616
rng range_seed_huge_int specimen seed 99999999999999999999999999999
rng overflow_seed_1e999 specimen seed 1e999
rng overflow_friction_neg1e999 material friction -1e999
rng range_stages_int32 protocol growth_stages 2147483648
rng range_stages_1e10 protocol growth_stages 1e10
rng range_relax_fraction protocol relax_steps 400.5
rng range_timestep_zero protocol timestep_safety 0
rng range_final_zero protocol final_axial_strain_pct 0
rng range_final_61 protocol final_axial_strain_pct 61
rng range_rate_zero protocol strain_rate_per_s 0
rng range_threads_huge output threads 4294967297
rng range_confining_neg protocol confining_kPa '[-100]'
rng range_confining_zero protocol confining_kPa '[0]'
rng range_confining_1e300 protocol confining_kPa '[1e300]'
rng range_confining_dup protocol confining_kPa '[100, 100]'
rng range_void_neg specimen void_ratio '[-1]'
rng range_void_zero specimen void_ratio '[0]'
rng range_void_1e300 specimen void_ratio '[1e300]'
rng range_void_count specimen void_ratio '[0.7, 0.7, 0.7, 0.7]'
rng range_passing_not100 grain_size passing_pct '[1, 8, 13, 40, 66, 89, 97, 99]'
rng range_sieve_descending grain_size sieve_mm '[2.0, 1.18, 0.85, 0.6, 0.425, 0.3, 0.25, 0.15]'
cfg range_sieve_length.json '{
  "grain_size": {
    "sieve_mm": [0.15, 0.25]
  }
}'
badcfg range_sieve_length 'range_sieve_length\.json(:3)?:.*grain_size\.(sieve_mm|passing_pct)'
rng range_sieve_empty grain_size sieve_mm '[]'
rng range_sieve_negative grain_size sieve_mm '[-0.15, 0.25, 0.3, 0.425, 0.6, 0.85, 1.18, 2.0]'
# A specimen of about 10^12 spheres: `run` must refuse it, not try to place it.
cfg giant.json '{
  "name": "giant",
  "grain_size": {"upscaling": 0.01},
  "specimen": {"diameter_mm": 2000, "height_mm": 4000},
  "protocol": {"preparation": "friction"}
}'
TMO=30 CHECK='want loss "a folder of the refused run was left" test ! -e "$W/giant"' \
  tc config run_giant_specimen fast 2 'giant\.json.*(particles|spheres|memory)' run "$D/giant.json" --out "$W/giant" --quiet
# Refused by run before the output folder is created.
CHECK='want loss "run left a folder for a refused config" test ! -e "$W/badrun1"' \
  tc config run_refuses_before_folder fast 2 'trailing_comma\.json:(6|7):' run "$D/trailing_comma.json" --out "$W/badrun1"
CHECK='want loss "run left a folder for a refused config" test ! -e "$W/badrun2"' \
  tc config run_refuses_unknown_field full 2 'unknown_nested\.json:4:' run "$D/unknown_nested.json" --out "$W/badrun2"
tc config synth_refuses_bad_config full 2 'dup_top\.json:3:' synth "$D/dup_top.json" --noise 1 --out "$W/badsynth"
tc config compare_refuses_bad_config fast 2 'type_name\.json:2:' compare "$D/type_name.json" --measured "$MEAS" --json "$W/c.json"
tc config snapshot_refuses_bad_config fast 2 'dotted_top\.json:3:' snapshot "$D/dotted_top.json" --out "$W/s.png"
tc config diagnose_refuses_bad_config full 2 'empty\.json:1:' diagnose "$D/empty.json" --measured "$MEAS" --json "$W/d.json"
tc config calibrate_refuses_bad_config full 2 'missing_brace\.json:[45]:' calibrate "$D/missing_brace.json" --measured "$MEAS" --json "$W/k.json"

# ---------------------------------------------------------------------------------------------
# 2. --set
# ---------------------------------------------------------------------------------------------
setc() { local name=$1 re=$2; shift 2; tc set "$name" "$(tier_of "$name")" 2 "$re" check "$T" "$@"; }
setc no_equals '--set material\.friction.*path\.to\.field=value' --set material.friction
setc not_utf8 'not valid UTF-8' --set "$(printf 'name=\227\377')"
setc empty_path '--set =0\.3' --set =0.3
setc empty_override '--set.*path\.to\.field=value' --set ''
setc unknown_path 'material\.frictoin.*no such field' --set material.frictoin=0.3
setc section_as_path 'material.*no such field' --set material=0.3
setc section_object_value 'material' --set 'material={"friction":0.3}'
setc bad_value 'material\.friction.*number' --set material.friction=abc
setc out_of_range 'material\.friction.*range' --set material.friction=-1
setc nan_value 'material\.friction.*number' --set material.friction=nan
setc inf_value 'material\.friction.*number' --set material.friction=inf
setc overflow_value 'specimen\.seed.*(finite|range|overflow|too large|not a number)' --set specimen.seed=1e999
setc object_value 'material\.friction' --set 'material.friction={"a":1}'
setc list_value 'material\.friction.*number' --set 'material.friction=[0.3]'
setc renamed_path 'consolidation_friction.*renamed.*preparation_friction' --set protocol.consolidation_friction=0.3
setc list_as_scalar 'confining_kPa.*list' --set protocol.confining_kPa=100
setc list_with_text 'confining_kPa.*entry 1' --set 'protocol.confining_kPa=[100,"x"]'
setc list_empty 'confining_kPa' --set 'protocol.confining_kPa=[]'
setc bool_as_number 'write_vtk.*true or false' --set output.write_vtk=1
setc choice_empty 'contact\.rolling' --set contact.rolling=
setc int_fraction 'specimen\.seed.*whole' --set specimen.seed=1.5
setc double_dot 'material\.\.friction' --set material..friction=0.3
setc json_pointer_path '/material/friction' --set /material/friction=0.3
setc below_leaf 'material\.friction\.x' --set material.friction.x=1
setc below_text_leaf 'name\.x' --set name.x=1
setc hex_value 'material\.friction.*number' --set material.friction=0x10
setc seed_huge_int 'specimen\.seed.*range' --set specimen.seed=99999999999999999999999
setc second_bad_of_two 'protocol\.final_axial_strain_pct' --set material.friction=0.3 --set protocol.final_axial_strain_pct=-5
tc set over_scalar_section full 2 'type_section_number\.json.*material' check "$D/type_section_number.json" --set material.friction=0.3
CHECK='want loss "run left a folder for a refused --set" test ! -e "$W/setrun"' \
  tc set run_refuses_before_folder fast 2 'material\.frictoin' run "$T" --out "$W/setrun" --set material.frictoin=0.3
tc set synth_bad_set full 2 'bogus\.field' synth "$T" --noise 1 --out "$W/setsynth" --set bogus.field=1
tc set compare_bad_set fast 2 'bogus\.field' compare "$T" --measured "$MEAS" --json "$W/c.json" --set bogus.field=1
tc set snapshot_bad_set full 2 'bogus\.field' snapshot "$T" --out "$W/s.png" --set bogus.field=1
tc set sweep_bad_set fast 2 'bogus\.field' sweep "$D/sweep_a.json" --out "$W/setsweep" --list --set bogus.field=1
tc set calibrate_bad_set full 2 'bogus\.field' calibrate "$T" --measured "$MEAS" --json "$W/k.json" --set bogus.field=1

# ---------------------------------------------------------------------------------------------
# 3. Options
# ---------------------------------------------------------------------------------------------
opt() { local name=$1 re=$2; shift 2; tc options "$name" "$(tier_of "$name")" 2 "$re" "$@"; }
# Specimen files (run --from-specimen): anything that is not a whole specimen is refused, named.
printf 'triaxlab-specimen 2\n{}\n' >"$D/future.specimen"
printf 'triaxlab-specimen 1\n{"engine": 1, "engine": 2}\n' >"$D/twice.specimen"
printf 'triaxlab-specimen 1\n{"confining_kPa": 100' >"$D/torn_header.specimen"
printf 'triaxlab-specimen 1\n[1, 2, 3]\n' >"$D/array.specimen"
: >"$D/empty.specimen"
tc options specimen_missing fast 2 'no\.specimen' run --from-specimen "$D/no.specimen" --out "$W/s1"
tc options specimen_is_a_config fast 2 'not a triaxlab specimen' run --from-specimen "$T" --out "$W/s1"
tc options specimen_empty fast 2 'empty\.specimen.*not a triaxlab specimen' run --from-specimen "$D/empty.specimen" --out "$W/s1"
tc options specimen_other_version fast 2 'another format version' run --from-specimen "$D/future.specimen" --out "$W/s1"
tc options specimen_key_twice fast 2 'twice' run --from-specimen "$D/twice.specimen" --out "$W/s1"
tc options specimen_torn_header fast 2 'ends inside the header' run --from-specimen "$D/torn_header.specimen" --out "$W/s1"
tc options specimen_header_not_object fast 2 'not a JSON object' run --from-specimen "$D/array.specimen" --out "$W/s1"
tc options specimen_folder fast 2 'a folder' run --from-specimen "$D" --out "$W/s1"
tc options specimen_device fast 2 'a device' run --from-specimen /dev/zero --out "$W/s1"
tc options specimen_with_seeds fast 2 'excludes|--seeds' run --from-specimen "$D/no.specimen" --seeds 2 --out "$W/s1"
tc options run_neither_config_nor_specimen fast 2 'config.*--from-specimen' run --out "$W/s1"
opt run_cores_negative '--cores' run "$T" --out "$W/o1" --cores -1
opt run_cores_huge '--cores' run "$T" --out "$W/o1" --cores 99999
opt run_cores_text '--cores' run "$T" --out "$W/o1" --cores abc
opt run_cores_fraction '--cores' run "$T" --out "$W/o1" --cores 1.5
opt run_seeds_zero '--seeds' run "$T" --out "$W/o1" --seeds 0
opt run_seeds_65 '--seeds' run "$T" --out "$W/o1" --seeds 65
opt run_seeds_negative '--seeds' run "$T" --out "$W/o1" --seeds -1
opt run_snapshot_every_negative '--snapshot-every' run "$T" --out "$W/o1" --snapshot-every -1
opt run_snapshot_every_text '--snapshot-every' run "$T" --out "$W/o1" --snapshot-every abc
opt run_color_by_unknown '--color-by.*bogus' run "$T" --out "$W/o2" --color-by bogus --quiet
opt run_color_by_unknown_frames '--color-by.*bogus' run "$T" --out "$W/o3" --color-by bogus --snapshot-every 50 --quiet
opt run_unknown_option 'frobnicate' run "$T" --out "$W/o1" --frobnicate
opt run_no_config 'config' run
opt run_two_configs 'tiny_b\.json|Extras|extra' run "$T" "$D/tiny_b.json" --out "$W/o1"
opt run_out_without_value '--out' run "$T" --out
opt no_subcommand 'subcommand'
opt unknown_subcommand 'frobnicate' frobnicate
opt band_cutoff_zero '--cutoff' band "$STATE" --cutoff 0
opt band_cutoff_huge '--cutoff' band "$STATE" --cutoff 1e9
opt band_cutoff_nan '--cutoff' band "$STATE" --cutoff nan
opt band_cutoff_inf '--cutoff' band "$STATE" --cutoff inf
opt band_smooth_negative '--smooth' band "$STATE" --smooth -1
opt band_smooth_nan '--smooth' band "$STATE" --smooth nan
opt band_margin_negative '--margin' band "$STATE" --margin -1
opt band_margin_nan '--margin' band "$STATE" --margin nan
opt band_margin_1e300 '--margin' band "$STATE" --margin 1e300
opt band_reference_missing 'no-ref\.vtp' band "$STATE" --reference "$D/no-ref.vtp"
opt band_reference_directory 'adir' band "$STATE" --reference "$D/adir"
MO=(--measured "$MEAS" --json "$W/m.json" --quiet)
opt diagnose_max_eval_zero '--max-evaluations' diagnose "$T" "${MO[@]}" --max-evaluations 0
opt diagnose_max_eval_negative '--max-evaluations' diagnose "$T" "${MO[@]}" --max-evaluations -5
opt diagnose_max_eval_huge '--max-evaluations' diagnose "$T" "${MO[@]}" --max-evaluations 10001
opt diagnose_max_eval_text '--max-evaluations' diagnose "$T" "${MO[@]}" --max-evaluations abc
opt diagnose_effects_misspelt '--effects.*cohesionn' diagnose "$T" "${MO[@]}" --effects cohesionn
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_effects_empty '--effects' diagnose "$T" "${MO[@]}" --effects ''
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_params_unknown '--params|material\.frictoin' diagnose "$T" "${MO[@]}" --params material.frictoin
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_params_text_field 'boundary\.lateral' diagnose "$T" "${MO[@]}" --params boundary.lateral
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_params_empty '--params' diagnose "$T" "${MO[@]}" --params ''
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_params_twice '--params|twice|material\.friction' diagnose "$T" "${MO[@]}" --params mu,material.friction
opt diagnose_cores_negative '--cores' diagnose "$T" "${MO[@]}" --cores -1
TMO=10 WORKS_IF_ACCEPTED=1 opt diagnose_cache_is_file '--cache.*good\.csv' diagnose "$T" "${MO[@]}" --cache "$MEAS"
opt diagnose_no_json '--json' diagnose "$T" --measured "$MEAS"
opt diagnose_no_measured '--measured' diagnose "$T" --json "$W/m.json"
opt diagnose_measured_missing 'no-such\.csv' diagnose "$T" --measured "$D/no-such.csv" --json "$W/m.json"
opt calibrate_hold_out_absent '--hold-out 999' calibrate "$T" "${MO[@]}" --hold-out 999
opt calibrate_hold_out_all '--hold-out' calibrate "$T" "${MO[@]}" --hold-out 100
TMO=10 WORKS_IF_ACCEPTED=1 opt calibrate_hold_out_nan '--hold-out' calibrate "$T" "${MO[@]}" --hold-out nan
opt calibrate_hold_out_text '--hold-out' calibrate "$T" "${MO[@]}" --hold-out abc
opt calibrate_add_misspelt '--add.*cohesionn' calibrate "$T" "${MO[@]}" --add cohesionn
TMO=10 WORKS_IF_ACCEPTED=1 opt calibrate_params_unknown '--params|material\.frictoin' calibrate "$T" "${MO[@]}" --params material.frictoin
opt calibrate_max_eval_zero '--max-evaluations' calibrate "$T" "${MO[@]}" --max-evaluations 0
opt calibrate_max_eval_negative '--max-evaluations' calibrate "$T" "${MO[@]}" --max-evaluations -5
TMO=10 WORKS_IF_ACCEPTED=1 opt calibrate_cache_is_file '--cache.*good\.csv' calibrate "$T" "${MO[@]}" --cache "$MEAS"
SO=(--out "$W/snap.png")
opt snapshot_size_zero '--size' snapshot "$STATE" "${SO[@]}" --size 0x0
opt snapshot_size_huge '--size' snapshot "$STATE" "${SO[@]}" --size 99999x99999
opt snapshot_size_garbage '--size' snapshot "$STATE" "${SO[@]}" --size garbage
opt snapshot_size_trailing '--size' snapshot "$STATE" "${SO[@]}" --size 800x600junk
opt snapshot_size_negative '--size' snapshot "$STATE" "${SO[@]}" --size -800x600
opt snapshot_size_one_number '--size' snapshot "$STATE" "${SO[@]}" --size 800
opt snapshot_color_unknown '--color-by' snapshot "$STATE" "${SO[@]}" --color-by bogus
opt snapshot_view_unknown '--view' snapshot "$STATE" "${SO[@]}" --view bogus
opt snapshot_strain_negative '--strain' snapshot "$T" "${SO[@]}" --strain -1
opt snapshot_strain_nan '--strain' snapshot "$T" "${SO[@]}" --strain nan
opt snapshot_exaggerate_negative '--exaggerate' snapshot "$STATE" "${SO[@]}" --exaggerate -1
opt snapshot_cut_angle_nan '--cut-angle' snapshot "$STATE" "${SO[@]}" --cut-angle nan --half-cut
# Frames for animate: two PNGs made by snapshot.
mkdir -p "$D/frames" "$D/frames_bad" "$D/frames_empty"
"$CLI" snapshot "$STATE" --out "$D/frames/frame_000000.png" --size 64x48 >/dev/null 2>&1
cp "$D/frames/frame_000000.png" "$D/frames/frame_000001.png" 2>/dev/null
printf 'not a png\n' >"$D/frames_bad/frame_000000.png"
opt animate_fps_zero '--fps' animate "$D/frames" --out "$W/a.mp4" --fps 0
opt animate_fps_negative '--fps' animate "$D/frames" --out "$W/a.mp4" --fps -1
opt animate_fps_huge '--fps' animate "$D/frames" --out "$W/a.mp4" --fps 1e9
opt animate_fps_nan '--fps' animate "$D/frames" --out "$W/a.mp4" --fps nan
opt animate_no_frames 'frames_empty' animate "$D/frames_empty" --out "$W/a.mp4"
opt animate_frames_is_file 'good\.csv' animate "$MEAS" --out "$W/a.mp4"
opt animate_frames_missing 'no-frames' animate "$D/no-frames" --out "$W/a.mp4"
opt animate_out_missing_folder 'nodir' animate "$D/frames" --out "$W/nodir/a.mp4"
opt animate_out_unknown_format 'a\.txt' animate "$D/frames" --out "$W/a.txt"
mkdir -p "$D/frames_mixed" && cp "$D/frames/frame_000000.png" "$D/frames_mixed/"
"$CLI" snapshot "$STATE" --out "$D/frames_mixed/frame_000001.png" --size 80x48 >/dev/null 2>&1
opt animate_frames_of_two_sizes 'frame_000001\.png: 80x48 pixels' animate "$D/frames_mixed" --out "$W/c.mp4"
opt animate_garbage_frame 'frame_000000\.png|frames_bad' animate "$D/frames_bad" --out "$W/b.mp4"
opt bench_sizes_zero '--sizes' bench --sizes 0
opt bench_sizes_1e9 '--sizes' bench --sizes 1000000000
opt bench_sizes_99 '--sizes' bench --sizes 99
opt bench_sizes_text '--sizes' bench --sizes abc
opt bench_sizes_float '--sizes' bench --sizes 1e9
opt bench_threads_zero '--threads' bench --sizes 100 --threads 0
opt bench_threads_huge '--threads' bench --sizes 100 --threads 2000
opt bench_steps_negative '--steps' bench --sizes 100 --steps -1
opt bench_kernel_unknown '--kernel' bench --sizes 100 --kernel bogus
opt bench_rolling_unknown '--rolling' bench --sizes 100 --rolling bogus
# soak: options checked, and the effects the energy ledger does not cover refused, before any work.
opt soak_steps_nan '--steps' soak "$T" --out "$W/sk" --steps nan
opt soak_steps_zero '--steps' soak "$T" --out "$W/sk" --steps 0
opt soak_spheres_negative '--spheres' soak "$T" --out "$W/sk" --spheres -5
opt soak_max_residual_negative '--max-residual' soak "$T" --out "$W/sk" --max-residual -0.1
opt soak_report_every_negative '--report-every' soak "$T" --out "$W/sk" --report-every -1
opt soak_wet 'liquid bridges' soak "$T" --out "$W/sk" --set contact.water_content=0.05
opt soak_yield 'plastic work' soak "$T" --out "$W/sk" --set contact.yield_pressure_Pa=1e8
opt soak_membrane 'membrane' soak "$T" --out "$W/sk" --set boundary.lateral=membrane
: >"$D/soak_out_is_a_file"
opt soak_out_is_a_file 'soak_out_is_a_file: is a file' soak "$T" --out "$D/soak_out_is_a_file"
opt synth_noise_negative '--noise' synth "$T" --out "$W/sy" --noise -1
opt synth_noise_101 '--noise' synth "$T" --out "$W/sy" --noise 101
opt synth_noise_nan '--noise' synth "$T" --out "$W/sy" --noise nan
opt synth_noise_missing '--noise' synth "$T" --out "$W/sy"
opt synth_seed_text '--seed' synth "$T" --out "$W/sy" --noise 1 --seed abc
opt synth_seed_huge '--seed' synth "$T" --out "$W/sy" --noise 1 --seed 1e30
opt synth_cores_negative '--cores' synth "$T" --out "$W/sy" --noise 1 --cores -1
opt compare_cores_negative '--cores' compare "$T" --measured "$MEAS" --json "$W/c.json" --cores -1
opt compare_no_json '--json' compare "$T" --measured "$MEAS"
opt sweep_cores_negative '--cores' sweep "$D/sweep_a.json" --out "$W/sw" --cores -1
opt measured_no_files 'files' measured
if [ "$HAVE_PLOTS" = 1 ]; then
  opt plot_missing_folder 'no-run' plot "$W/no-run"
  opt plot_folder_without_tests 'adir' plot "$D/adir"
  opt plot_run_dir_is_file 'good\.csv' plot "$MEAS"
  opt plot_size_zero '--size' plot "$W/run0" --out "$W/p1" --size 0x0
  opt plot_size_garbage '--size' plot "$W/run0" --out "$W/p1" --size garbage
  mkdir -p "$D/plot_seed" && cp "$W/run0/test_100kPa.csv" "$D/plot_seed/test_100kPa_seed99999999999999999999.csv"
  opt plot_huge_seed_in_name 'seed99999999999999999999' plot "$D/plot_seed" --out "$W/p2"
  mkdir -p "$D/plot_bad" && { head -3 "$W/run0/test_100kPa.csv"; echo "abc,def"; } >"$D/plot_bad/test_100kPa.csv"
  opt plot_damaged_csv 'plot_bad/test_100kPa\.csv' plot "$D/plot_bad" --out "$W/p3"
else
  skip_case options "this CLI has no plot command (built without the GUI): the plot option cases are skipped"
fi
opt sweep_report_not_sweep 'adir.*sweep' sweep-report "$D/adir"
opt sweep_report_file 'good\.csv' sweep-report "$MEAS"

# ---------------------------------------------------------------------------------------------
# 4. Measurement files: lab CSV and Karlsruhe .dat
# ---------------------------------------------------------------------------------------------
# csv NAME: a lab CSV from stdin; meas NAME REGEX: `measured` must refuse it, naming it.
csv() { cat >"$D/$1.csv"; }
meas() { tc measured "$1" "$(tier_of "$1")" 2 "$2" measured "$D/$1.csv"; }
ROWS=$'0,0,0\n0.5,60,0.05\n1,100,0.08\n1.5,130,0.09\n2,150,0.08\n2.5,160,0.05'
printf '# sigma3_kPa: 100\n%s\n' "$ROWS" | csv no_header
meas no_header 'no_header\.csv:2:.*eps_a_pct'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa\n0,0\n1,100\n2,150\n' | csv missing_column
meas missing_column 'missing_column\.csv:2:.*eps_v_pct'
printf '# sigma3_kPa: 100\neps_a_pct,q_psi,eps_v_pct\n%s\n' "$ROWS" | csv unit_q_psi
meas unit_q_psi 'unit_q_psi\.csv:2:.*q_psi'
printf '# sigma3_kPa: 100\neps_a (mm),q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv unit_eps_mm
meas unit_eps_mm 'unit_eps_mm\.csv:2:.*eps_a \(mm\)'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,deviator (kPa),eps_v_pct\n0,0,0,0\n1,100,100,0.1\n2,150,150,0.1\n' | csv two_q_columns
meas two_q_columns 'two_q_columns\.csv:2:.*q'
printf '# sigma3_kPa: 100\n# convention: tension positive\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv convention_unknown
meas convention_unknown 'convention_unknown\.csv:2:.*convention'
printf '# sigma3_kPa: 100\n# column q: deviator\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv column_map_missing
meas column_map_missing 'column_map_missing\.csv:2:.*deviator'
printf '# sigma3_kPa: 100\n# column stress: q_kPa\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv column_map_role
meas column_map_role 'column_map_role\.csv:2:.*stress'
printf 'eps_a_pct,q_kPa,eps_v_pct,sigma3_kPa\n0,0,0,100\n1,100,0.1,150\n2,150,0.1,200\n3,160,0.1,250\n' | csv sigma3_column_varies
meas sigma3_column_varies 'sigma3_column_varies\.csv:1:.*sigma3'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct,sigma3_kPa\n0,0,0,200\n1,100,0.1,200\n2,150,0.1,200\n3,160,0.1,200\n' | csv sigma3_column_contradicts
meas sigma3_column_contradicts 'sigma3_column_contradicts\.csv:1:.*sigma3'
printf 'eps_a_pct,q_kPa,eps_v_pct,sigma3_kPa\n0,0,0,nan\n1,100,0.1,100\n2,150,0.1,100\n' | csv sigma3_column_nan
meas sigma3_column_nan 'sigma3_column_nan\.csv:2:.*sigma3'
printf '# sigma3_kPa: 100\neps_a_pct\tq_kPa\teps_v_pct\n0\t0\t0\n1\tabc\t0.1\n2\t150\t0.1\n' | csv tab_text_cell
meas tab_text_cell 'tab_text_cell\.csv:4:.*q_kPa'
printf '# sigma3_kPa: 100\neps_a,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv unit_eps_fraction
meas unit_eps_fraction 'unit_eps_fraction\.csv:2:.*eps_a'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct,q_kPa\n0,0,0,0\n1,100,0.1,100\n2,150,0.1,150\n' | csv duplicate_column
meas duplicate_column 'duplicate_column\.csv:2:.*q_kPa.*twice'
printf '# sigma3_kPa: 100\n# sigma3_kPa: 200\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv two_sigma3
meas two_sigma3 'two_sigma3\.csv:2:.*sigma3_kPa'
printf '# e0: 0.7\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv missing_sigma3
meas missing_sigma3 'missing_sigma3\.csv.*sigma3_kPa'
for v in -100 0 nan abc 1e300 inf '100 kPa' ''; do
  n=sigma3_$(echo "$v" | tr -c 'a-z0-9\n' '_' | sed 's/^$/empty/')
  printf '# sigma3_kPa: %s\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$v" "$ROWS" | csv "$n"
  meas "$n" "$n\\.csv:1:.*sigma3"
done
for v in -0.5 abc nan 0 1e300; do
  n=e0_$(echo "$v" | tr -c 'a-z0-9\n' '_')
  printf '# sigma3_kPa: 100\n# e0: %s\neps_a_pct,q_kPa,eps_v_pct\n%s\n' "$v" "$ROWS" | csv "$n"
  meas "$n" "$n\\.csv:2:.*e0"
done
cell() {   # cell NAME ROW3: the third data row (line 5) replaced
  printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n0.5,60,0.05\n%s\n1.5,130,0.09\n2,150,0.08\n' "$2" | csv "$1"
  meas "$1" "$1\\.csv:5:"
}
cell cell_nan '1,nan,0.08'
cell cell_inf '1,100,inf'
cell cell_1e300 '1,1e300,0.08'
cell cell_text '1,abc,0.08'
cell cell_empty '1,,0.08'
cell cell_decimal_comma '1,100,0,08'
cell cell_extra_value '1,100,0.08,7'
cell cell_missing_value '1,100'
cell cell_number_with_unit '1,100kPa,0.08'
cell cell_eps_200pct '200,100,0.08'
cell cell_second_header 'eps_a_pct,q_kPa,eps_v_pct'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,100,0.1\n' | csv too_few_rows
meas too_few_rows 'too_few_rows\.csv.*(3|rows)'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n' | csv header_only
meas header_only 'header_only\.csv.*rows'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,100,0.1\n2,150,0.1\n1,120,0.1\n3,160,0.1\n' | csv unloading
meas unloading 'unloading\.csv:6:.*eps_a'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n1,-100,0.1\n2,-150,0.1\n3,-160,0.1\n' | csv q_negative
meas q_negative 'q_negative\.csv:3:.*q'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0,0\n-1,100,0.1\n-2,150,0.1\n-3,160,0.1\n' | csv eps_negative
meas eps_negative 'eps_negative\.csv.*eps_a'
printf '# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n1,0,0\n1,100,0.1\n1,150,0.1\n' | csv eps_constant
meas eps_constant 'eps_constant\.csv.*eps_a'
printf '# sigma3_kPa: 100\neps_a_pct;q_kPa;eps_v_pct\n0,0,0\n1,100,0.1\n2,150,0.1\n' | csv mixed_delimiters
meas mixed_delimiters 'mixed_delimiters\.csv:3:'
printf '# sigma3_kPa: 100\n"eps_a_pct,q_kPa,eps_v_pct\n%s\n' "$ROWS" | csv unterminated_quote
meas unterminated_quote 'unterminated_quote\.csv:2:'
printf '# sigma3_kPa: 100\n# e0: 0.7\n' | csv metadata_only
meas metadata_only 'metadata_only\.csv.*header'
: | csv empty
meas empty 'empty\.csv'
python3 -c 'import random,sys; r=random.Random(5); open(sys.argv[1],"wb").write(bytes(r.randrange(256) for _ in range(8192)))' "$D/garbage.csv"
meas garbage 'garbage\.csv'
python3 - "$D/rows_1e6.csv" <<'EOF'
import sys
with open(sys.argv[1], "w") as f:
    f.write("# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n")
    f.writelines(f"{i * 1e-5:.5f},{min(i, 500) * 0.3:.1f},0.1\n" for i in range(1000001))
EOF
TMO=30 meas rows_1e6 'rows_1e6\.csv:[0-9]+:.*rows'
python3 - "$D/wide_header.csv" <<'EOF'
import sys
with open(sys.argv[1], "w") as f:
    f.write("# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct," + ",".join(f"c{i}" for i in range(200000)) + "\n")
EOF
TMO=5 meas wide_header 'wide_header\.csv'
python3 -c 'import sys; f=open(sys.argv[1],"w"); f.write("# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n"); f.write("#" * (70 << 20) + "\n")' "$D/size_70M.csv"
TMO=30 meas size_70M 'size_70M\.csv.*MiB'
selected full && python3 -c 'import sys; open(sys.argv[1],"w").write("# sigma3_kPa: 100\neps_a_pct,q_kPa,eps_v_pct\n0,0," + "1" * (30 << 20) + "\n")' "$D/long_cell.csv"
TMO=30 meas long_cell 'long_cell\.csv:3:'
tc measured directory fast 2 'adir' measured "$D/adir"
tc measured dev_null full 2 '/dev/null' measured /dev/null
TMO=10 tc measured fifo fast 2 'fifo' measured "$D/fifo"
tc measured missing fast 2 'no-such\.csv' measured "$D/no-such.csv"
tc measured second_file_bad full 2 'unit_q_psi\.csv' measured "$MEAS" "$D/unit_q_psi.csv"
# Karlsruhe .dat
KA=$D/ka/TMD17.dat
kadat() {   # kadat DIR NAME: a copy of TMD17.dat (stdin: a sed script) with the tests table
  mkdir -p "$D/$1"
  cp "$D/ka/tests.csv" "$D/$1/tests.csv"
  sed -e "$(cat)" "$KA" >"$D/$1/$2.dat"
}
echo '1s/.*/foo bar baz/' | kadat ka_header TMD17
tc measured dat_bad_header fast 2 'TMD17\.dat:1:' measured "$D/ka_header/TMD17.dat"
mkdir -p "$D/ka_notable" && cp "$KA" "$D/ka_notable/"
tc measured dat_missing_tests_csv fast 2 'tests\.csv' measured "$D/ka_notable/TMD17.dat"
echo 's/^//' | kadat ka_norow TMDX
tc measured dat_no_row fast 2 'tests\.csv.*TMDX' measured "$D/ka_norow/TMDX.dat"
echo '10s/\t[^\t]*$//' | kadat ka_short TMD17
tc measured dat_short_row fast 2 'TMD17\.dat:10:' measured "$D/ka_short/TMD17.dat"
echo '12s/^[^\t]*/abc/' | kadat ka_text TMD17
tc measured dat_text_cell fast 2 'TMD17\.dat:12:.*eps1' measured "$D/ka_text/TMD17.dat"
echo '12s/^[^\t]*/nan/' | kadat ka_nan TMD17
tc measured dat_nan_cell full 2 'TMD17\.dat:12:.*eps1' measured "$D/ka_nan/TMD17.dat"
echo '12s/^[^\t]*/-5/' | kadat ka_unload TMD17
tc measured dat_unloading fast 2 'TMD17\.dat:12:.*eps_a' measured "$D/ka_unload/TMD17.dat"
echo 's/^//' | kadat ka_tworows TMD17
grep '^TMD17,' "$D/ka/tests.csv" >>"$D/ka_tworows/tests.csv"
tc measured dat_two_table_rows full 2 'tests\.csv:[0-9]+:.*TMD17' measured "$D/ka_tworows/TMD17.dat"
echo 's/^//' | kadat ka_badsigma TMD17
sed -i 's/^TMD17,[^,]*,/TMD17,abc,/' "$D/ka_badsigma/tests.csv"
tc measured dat_table_text_sigma fast 2 'tests\.csv:[0-9]+:.*sigma_r0_kPa' measured "$D/ka_badsigma/TMD17.dat"
echo 's/^//' | kadat ka_negsigma TMD17
sed -i 's/^TMD17,[^,]*,/TMD17,-100,/' "$D/ka_negsigma/tests.csv"
tc measured dat_table_negative_sigma full 2 'tests\.csv:[0-9]+:.*sigma_r0_kPa' measured "$D/ka_negsigma/TMD17.dat"
echo 's/^//' | kadat ka_e0zero TMD17
sed -i 's/^\(TMD17,[^,]*,[^,]*,\)[^,]*/\10/' "$D/ka_e0zero/tests.csv"
tc measured dat_table_e0_zero full 2 'tests\.csv:[0-9]+:.*e0' measured "$D/ka_e0zero/TMD17.dat"
echo 's/^//' | kadat ka_emptytable TMD17
: >"$D/ka_emptytable/tests.csv"
tc measured dat_table_empty full 2 'tests\.csv.*TMD17' measured "$D/ka_emptytable/TMD17.dat"
mkdir -p "$D/ka_tabledir/tests.csv" && cp "$KA" "$D/ka_tabledir/"
tc measured dat_table_directory full 2 'tests\.csv' measured "$D/ka_tabledir/TMD17.dat"
mkdir -p "$D/ka_empty" && : >"$D/ka_empty/TMD17.dat" && cp "$D/ka/tests.csv" "$D/ka_empty/"
tc measured dat_empty fast 2 'TMD17\.dat:1:' measured "$D/ka_empty/TMD17.dat"
echo '4,$d' | kadat ka_headeronly TMD17
tc measured dat_header_only fast 2 'TMD17\.dat.*rows' measured "$D/ka_headeronly/TMD17.dat"
echo '6,$d' | kadat ka_tworows_data TMD17
tc measured dat_two_data_rows full 2 'TMD17\.dat.*rows' measured "$D/ka_tworows_data/TMD17.dat"
# The measured set of compare, refused before any simulation.
tc measured compare_bad_csv fast 2 'unit_q_psi\.csv:2:' compare "$T" --measured "$D/unit_q_psi.csv" --json "$W/c.json"
# Rows too coarse for the model's strain range (0.5 %): a clear refusal, not an internal error.
TMO=30 tc measured compare_coarse_rows full 2 'coarse\.csv' compare "$T" --measured "$D/coarse.csv" --json "$W/c.json"
tc measured compare_same_pressure_twice fast 2 'sigma3|100 kPa|twice|same' compare "$T" --measured "$MEAS" "$MEAS" --json "$W/c.json"
tc measured compare_measured_directory full 2 'adir' compare "$T" --measured "$D/adir" --json "$W/c.json"
tc measured diagnose_bad_dat fast 2 'TMD17\.dat:10:' diagnose "$T" --measured "$D/ka_short/TMD17.dat" --json "$W/d.json"
tc measured calibrate_bad_csv full 2 'cell_text\.csv:5:' calibrate "$T" --measured "$D/cell_text.csv" --json "$W/k.json"

# ---------------------------------------------------------------------------------------------
# 5. State files (band, snapshot)
# ---------------------------------------------------------------------------------------------
vtp() { local name=$1; shift; python3 "$HERE/mkvtp.py" "$D/$name.vtp" "$@"; }
# stc NAME REGEX: band and snapshot must both refuse state NAME.vtp
stc() {
  tc state "band_$1" "$(tier_of "$1")" 2 "$2" band "$D/$1.vtp"
  tc state "snapshot_$1" "$(tier_of "$1")" 2 "$2" snapshot "$D/$1.vtp" --out "$W/st.png" --size 64x48
}
vtp zero_spheres --n 0
stc zero_spheres 'zero_spheres\.vtp.*spheres'
vtp one_sphere --n 1
tc state band_one_sphere fast 2 'one_sphere\.vtp.*1 spheres?' band "$D/one_sphere.vtp"
vtp two_spheres --n 2
tc state band_two_spheres full 2 'two_spheres\.vtp.*2 spheres' band "$D/two_spheres.vtp"
vtp spheres_49 --n 49
tc state band_49_spheres full 2 'spheres_49\.vtp.*49' band "$D/spheres_49.vtp"
vtp nan_position --bad 3:x=nan
stc nan_position 'nan_position\.vtp.*sphere 3'
vtp inf_position --bad 5:z=inf
stc inf_position 'inf_position\.vtp.*sphere 5'
vtp zero_radius --bad 7:radius=0
stc zero_radius 'zero_radius\.vtp.*sphere 7.*radius'
vtp negative_radius --bad 7:radius=-0.002
stc negative_radius 'negative_radius\.vtp.*sphere 7.*radius'
vtp nan_radius --bad 0:radius=nan
tc state band_nan_radius full 2 'nan_radius\.vtp.*sphere 0' band "$D/nan_radius.vtp"
vtp nan_displacement --bad 9:dx=nan
tc state band_nan_displacement full 2 'nan_displacement\.vtp.*sphere 9' band "$D/nan_displacement.vtp"
vtp text_position --bad 3:x=abc
stc text_position 'text_position\.vtp'
vtp no_radius --drop radius
stc no_radius "no_radius\\.vtp.*radius"
vtp no_displacement --drop displacement
tc state band_no_displacement fast 2 'no_displacement\.vtp.*displacement' band "$D/no_displacement.vtp"
vtp no_velocity --drop velocity
tc state band_no_velocity full 2 'no_velocity\.vtp.*velocity' band "$D/no_velocity.vtp"
vtp no_position --drop position
stc no_position 'no_position\.vtp'
vtp displacement_2d --components displacement=2
tc state band_displacement_2_components full 2 'displacement_2d\.vtp.*displacement' band "$D/displacement_2d.vtp"
vtp no_field_data --no-field-data
stc no_field_data 'no_field_data\.vtp.*platen_z'
vtp platens_inverted --platens 0.08 0.0
stc platens_inverted 'platens_inverted\.vtp.*platen'
vtp platens_nan --platens nan 0.08
tc state band_platens_nan full 2 'platens_nan\.vtp.*platen' band "$D/platens_nan.vtp"
vtp segment_zero --segment-radius 0
stc segment_zero 'segment_zero\.vtp.*segment_radius'
vtp segments_5000 --segments 5000
tc state band_5000_segments full 2 'segments_5000\.vtp.*segment' band "$D/segments_5000.vtp"
vtp declared_1e12 --n 10 --declare-points 1000000000000
stc declared_1e12 'declared_1e12\.vtp'
vtp declared_more --n 100 --declare-points 1000
stc declared_more 'declared_more\.vtp'
vtp declared_negative --n 100 --declare-points -5
tc state band_declared_negative full 2 'declared_negative\.vtp' band "$D/declared_negative.vtp"
printf 'this is not XML\n' >"$D/not_xml.vtp"
stc not_xml 'not_xml\.vtp'
head -c $(($(stat -c %s "$STATE") / 2)) "$STATE" >"$D/truncated.vtp"
stc truncated 'truncated\.vtp'
head -c 300 "$STATE" >"$D/truncated_header.vtp"
tc state band_truncated_in_header full 2 'truncated_header\.vtp' band "$D/truncated_header.vtp"
: >"$D/empty.vtp"
stc empty 'empty\.vtp'
cp "$D/garbage.json" "$D/garbage.vtp"
stc garbage 'garbage\.vtp'
mkdir -p "$D/dir.vtp"
stc dir 'dir\.vtp'
cat >"$D/laughs.vtp" <<'EOF'
<?xml version="1.0"?>
<!DOCTYPE VTKFile [
<!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
<!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
<!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
<!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
<!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
<!ENTITY h "&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;">
<!ENTITY i "&h;&h;&h;&h;&h;&h;&h;&h;&h;&h;">
]>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian"><PolyData><Piece NumberOfPoints="1"><PointData><DataArray type="Float64" Name="radius" format="ascii">&i;</DataArray></PointData></Piece></PolyData></VTKFile>
EOF
TMO=20 stc laughs 'laughs\.vtp'
sed 's/PolyData/UnstructuredGrid/g' "$D/zero_spheres.vtp" >"$D/unstructured.vtp"
stc unstructured 'unstructured\.vtp'
printf '# vtk DataFile Version 3.0\nlegacy\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0 0 0\n' >"$D/legacy.vtp"
stc legacy 'legacy\.vtp'
# Found by fuzzing (tests/fuzz/corpus/state): files on which VTK's reader crashed or allocated
# what a damaged size header said.
cp "$SRC/tests/fuzz/corpus/state/crash-no-type-attribute.vtp" "$D/no_type.vtp"
stc no_type "no_type\\.vtp.*'time' without a type"
cp "$SRC/tests/fuzz/corpus/state/crash-binary-size-header.vtp" "$D/size_header.vtp"
stc size_header 'size_header\.vtp.*base64'
python3 - "$D/segments_3.vtp" "$D/huge_block.vtp" <<'PY'
import base64, struct, sys
# A binary radius array whose size header claims 2^40 bytes.
block = base64.b64encode(struct.pack('<Q', 1 << 40) + struct.pack('<d', 0.001)).decode()
with open(sys.argv[2], 'w') as f:
    f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
            '<PolyData><Piece NumberOfPoints="1"><PointData>'
            f'<DataArray type="Float64" Name="radius" format="binary">{block}</DataArray>'
            '</PointData></Piece></PolyData></VTKFile>\n')
PY
stc huge_block 'huge_block\.vtp.*declares 1099511627776 bytes'
# A damaged membrane file beside a good state: named, bad input (2).
vtp withmem_particles
printf '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1"><PolyData><Piece NumberOfPoints="0"></Piece></PolyData></VTKFile>\n' >"$D/withmem_membrane.vtp"
stc withmem_particles 'withmem_membrane\.vtp'
vtp ref_100 --n 100
tc state band_reference_other_count fast 2 'ref_100\.vtp.*100' band "$STATE" --reference "$D/ref_100.vtp"
tc state band_reference_damaged full 2 'nan_position\.vtp.*sphere 3' band "$STATE" --reference "$D/nan_position.vtp"

# ---------------------------------------------------------------------------------------------
# 6. Sweep files (refused by `sweep --list`, which writes nothing, and by `sweep`)
# ---------------------------------------------------------------------------------------------
mkdir -p "$D/sw"
cp "$T" "$D/sw/tiny.json"
swp() { printf '%s' "$2" >"$D/sw/$1.json"; }
# swc NAME REGEX [TIER]: sweep --list must refuse it (exit 2), naming the file
swc() { tc sweep "$1" "$(tier_of "$1")" 2 "$2" sweep "$D/sw/$1.json" --out "$W/sw_$1" --list; }
swp unknown_key '{
  "base": "tiny.json",
  "varry": [{"param": "material.friction", "values": [0.3]}]
}'
swc unknown_key 'unknown_key\.json:3:.*varry'
swp missing_base '{
  "vary": [{"param": "material.friction", "values": [0.3]}]
}'
swc missing_base 'missing_base\.json.*base'
swp base_number '{
  "base": 5
}'
swc base_number 'base_number\.json:2:.*base'
swp base_missing '{
  "base": "no-such.json"
}'
swc base_missing 'base_missing\.json:2:.*no-such\.json'
swp base_directory '{
  "base": "."
}'
swc base_directory 'base_directory\.json|base configuration.*folder'
printf '{"name": "x",}' >"$D/sw/bad_base.json"
swp base_invalid '{
  "base": "bad_base.json"
}'
swc base_invalid 'bad_base\.json:1:'
swp base_dev_zero '{
  "base": "/dev/zero"
}'
swc base_dev_zero '/dev/zero'
swp base_fifo "{
  \"base\": \"$D/fifo\"
}"
TMO=10 swc base_fifo 'fifo'
swp vary_unknown_field '{
  "base": "tiny.json",
  "vary": [
    {"param": "material.frictoin", "values": [0.3]}
  ]
}'
swc vary_unknown_field 'vary_unknown_field\.json:[34]:.*material\.frictoin'
swp vary_no_param '{
  "base": "tiny.json",
  "vary": [{"parm": "material.friction", "values": [0.3]}]
}'
swc vary_no_param 'vary_no_param\.json:3:.*param'
swp vary_values_scalar '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "values": 0.3}]
}'
swc vary_values_scalar 'vary_values_scalar\.json:3:.*values'
swp vary_values_empty '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "values": []}]
}'
swc vary_values_empty 'vary_values_empty\.json:3:.*values'
swp vary_invalid_case '{
  "base": "tiny.json",
  "vary": [
    {"param": "material.friction", "values": [0.3, -1]}
  ]
}'
swc vary_invalid_case 'vary_invalid_case\.json:4:.*material\.friction'
swp vary_object_value '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "values": [{"a": 1}]}]
}'
swc vary_object_value 'vary_object_value\.json.*material\.friction'
swp vary_twice '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "values": [0.3]}, {"param": "material.friction", "values": [0.4]}]
}'
swc vary_twice 'vary_twice\.json:3:.*twice'
swp vary_not_list '{
  "base": "tiny.json",
  "vary": {"param": "material.friction", "values": [0.3]}
}'
swc vary_not_list 'vary_not_list\.json:3:.*vary'
swp vary_entry_string '{
  "base": "tiny.json",
  "vary": ["material.friction"]
}'
swc vary_entry_string 'vary_entry_string\.json:3:.*param'
rngc() {   # rngc NAME RANGE_TEXT
  swp "$1" "{
  \"base\": \"tiny.json\",
  \"vary\": [{\"param\": \"material.friction\", \"range\": $2}]
}"
  swc "$1" "$1\\.json:3:.*range"
}
rngc range_count_zero '[0.1, 0.5, 0]'
rngc range_count_negative '[0.1, 0.5, -3]'
rngc range_count_1e12 '[0.1, 0.5, 1000000000000]'
rngc range_count_1e12_float '[0.1, 0.5, 1e12]'
rngc range_count_huge_int '[0.1, 0.5, 99999999999999999999]'
rngc range_count_fraction '[0.1, 0.5, 2.5]'
rngc range_text_ends '["a", "b", 3]'
rngc range_two_entries '[0.1, 0.5]'
rngc range_overflow_ends '[-1e308, 1e308, 3]'
swp log_range_zero '{
  "base": "tiny.json",
  "vary": [{"param": "material.shear_modulus_Pa", "log_range": [0, 1e9, 3]}]
}'
swc log_range_zero 'log_range_zero\.json:3:.*log_range'
swp two_huge_axes '{
  "base": "tiny.json",
  "vary": [
    {"param": "material.friction", "range": [0.1, 0.5, 100000]},
    {"param": "material.shear_modulus_Pa", "log_range": [1e8, 1e9, 100000]}
  ]
}'
TMO=20 swc two_huge_axes 'two_huge_axes\.json.*(cases|split)'
TMO=20 tc sweep two_huge_axes_run fast 2 'two_huge_axes\.json.*(cases|split)' sweep "$D/sw/two_huge_axes.json" --out "$W/sw_huge_run"
selected full && python3 - "$D/sw/two_huge_value_lists.json" <<'EOF'
import json, sys
v = [round(0.1 + 0.4 * i / 99999, 9) for i in range(100000)]
g = [1e8 + i for i in range(100000)]
json.dump({"base": "tiny.json", "vary": [{"param": "material.friction", "values": v},
                                        {"param": "material.shear_modulus_Pa", "values": g}]}, open(sys.argv[1], "w"))
EOF
TMO=20 swc two_huge_value_lists 'two_huge_value_lists\.json.*(cases|split)'
swp one_huge_axis '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "range": [0.1, 0.5, 100000]}]
}'
TMO=20 swc one_huge_axis 'one_huge_axis\.json.*(cases|split)'
smp() {   # smp NAME SAMPLE_TEXT REGEX
  swp "$1" "{
  \"base\": \"tiny.json\",
  \"sample\": $2
}"
  swc "$1" "$1\\.json:3:.*$3"
}
smp sample_count_zero '{"method": "lhs", "count": 0, "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' count
smp sample_count_text '{"method": "lhs", "count": "10", "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' count
smp sample_count_1e12 '{"method": "lhs", "count": 1e12, "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' count
smp sample_count_fraction '{"method": "sobol", "count": 2.5, "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' count
smp sample_method_unknown '{"method": "grid", "count": 4, "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' method
smp sample_method_number '{"method": 1, "count": 4, "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' method
smp sample_params_empty '{"method": "lhs", "count": 4, "params": []}' params
smp sample_range_inverted '{"method": "lhs", "count": 4, "params": [{"param": "material.friction", "range": [0.5, 0.1]}]}' range
smp sample_seed_text '{"method": "lhs", "count": 4, "seed": "x", "params": [{"param": "material.friction", "range": [0.1, 0.5]}]}' seed
smp sample_integer_text '{"method": "lhs", "count": 4, "params": [{"param": "specimen.seed", "range": [1, 9], "integer": "yes"}]}' integer
smp sample_not_object '[1, 2]' sample
smp sample_out_of_range_case '{"method": "lhs", "count": 4, "params": [{"param": "material.friction", "range": [-5, -1]}]}' material.friction
swp sample_times_grid '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "range": [0.1, 0.5, 20]}],
  "sample": {"method": "lhs", "count": 100000, "params": [{"param": "material.shear_modulus_Pa", "range": [1e8, 1e9]}]}
}'
TMO=20 swc sample_times_grid 'sample_times_grid\.json.*(cases|split)'
swp name_number '{
  "name": 5,
  "base": "tiny.json"
}'
swc name_number 'name_number\.json:2:.*name'
swp description_list '{
  "description": ["a"],
  "base": "tiny.json"
}'
swc description_list 'description_list\.json:2:.*description'
swp outputs_number '{
  "base": "tiny.json",
  "outputs": [5]
}'
swc outputs_number 'outputs_number\.json:3:.*outputs'
swp outputs_unknown '{
  "base": "tiny.json",
  "outputs": ["E50_MPa", "no_such_quantity"]
}'
swc outputs_unknown 'outputs_unknown\.json:3:.*no_such_quantity'
swp outputs_not_list '{
  "base": "tiny.json",
  "outputs": "E50_MPa"
}'
swc outputs_not_list 'outputs_not_list\.json:3:.*outputs'
swp relation_no_kind '{
  "base": "tiny.json",
  "relations": [{"x": "material.friction", "y": "E50_MPa"}]
}'
swc relation_no_kind 'relation_no_kind\.json:3:.*kind'
swp relation_family_not_varied '{
  "base": "tiny.json",
  "relations": [{"kind": "linear", "x": "material.friction", "y": "E50_MPa", "family": "contact.rolling"}]
}'
swc relation_family_not_varied 'relation_family_not_varied\.json:3:.*family'
swp relation_number '{
  "base": "tiny.json",
  "relations": [5]
}'
swc relation_number 'relation_number\.json:3:.*relations'
swp relation_no_y '{
  "base": "tiny.json",
  "relations": [{"kind": "linear", "x": "material.friction"}]
}'
swc relation_no_y 'relation_no_y\.json:3:.*(x and y|y)'
swp curves_family_not_varied '{
  "base": "tiny.json",
  "curves": [{"x": "eps_a_pct", "y": "q_kPa", "family": "contact.rolling"}]
}'
swc curves_family_not_varied 'curves_family_not_varied\.json:3:.*family'
swp curves_number '{
  "base": "tiny.json",
  "curves": [5]
}'
swc curves_number 'curves_number\.json:3:.*curves'
swp confining_negative '{
  "base": "tiny.json",
  "confining_kPa": [-100]
}'
swc confining_negative 'confining_negative\.json:3:.*confining_kPa'
swp confining_empty '{
  "base": "tiny.json",
  "confining_kPa": []
}'
swc confining_empty 'confining_empty\.json:3:.*confining_kPa'
swp confining_text '{
  "base": "tiny.json",
  "confining_kPa": "100"
}'
swc confining_text 'confining_text\.json:3:.*confining_kPa'
swp set_not_object '{
  "base": "tiny.json",
  "set": ["material.friction=0.3"]
}'
swc set_not_object 'set_not_object\.json:3:.*set'
swp set_unknown '{
  "base": "tiny.json",
  "set": {
    "material.frictoin": 0.3
  }
}'
swc set_unknown 'set_unknown\.json:4:.*material\.frictoin'
swp set_bad_value '{
  "base": "tiny.json",
  "set": {
    "material.friction": "x"
  }
}'
swc set_bad_value 'set_bad_value\.json:[34]:.*material\.friction'
swp top_array '[{"base": "tiny.json"}]'
swc top_array 'top_array\.json:1:'
: >"$D/sw/empty.json"
swc empty 'empty\.json:1:'
swp overflow_number '{
  "base": "tiny.json",
  "vary": [{"param": "material.friction", "values": [1e999]}]
}'
swc overflow_number 'overflow_number\.json:3:'
swp duplicate_key '{
  "base": "tiny.json",
  "base": "other.json"
}'
swc duplicate_key 'duplicate_key\.json:3:.*twice'
tc sweep sweep_file_directory fast 2 'adir' sweep "$D/adir" --out "$W/sw_dir" --list
TMO=10 tc sweep sweep_file_fifo fast 2 'fifo' sweep "$D/fifo" --out "$W/sw_fifo" --list
swp base_is_itself '{
  "base": "base_is_itself.json",
  "vary": [{"param": "material.friction", "values": [0.3]}]
}'
swc base_is_itself 'base_is_itself\.json.*(vary|base)'
# Without --list too: refused before the folder is made.
CHECK='want loss "a refused sweep left its folder" test ! -e "$W/sw_run_bad"' \
  tc sweep refused_before_folder fast 2 'vary_invalid_case\.json:4:' sweep "$D/sw/vary_invalid_case.json" --out "$W/sw_run_bad"

# ---------------------------------------------------------------------------------------------
# 7. Output locations
# ---------------------------------------------------------------------------------------------
: >"$D/a_file"
tc output run_out_empty fast 2 '--out' run "$T" --out ''
tc output run_out_is_file fast 2 'a_file' run "$T" --out "$D/a_file"
tc output run_out_under_file fast 2 'a_file' run "$T" --out "$D/a_file/sub"
tc output synth_out_empty fast 2 '--out' synth "$T" --noise 1 --out ''
tc output synth_out_is_file fast 2 'a_file' synth "$T" --noise 1 --out "$D/a_file"
tc output sweep_out_empty fast 2 '--out' sweep "$D/sweep_a.json" --out ''
tc output sweep_out_is_file fast 2 'a_file' sweep "$D/sweep_a.json" --out "$D/a_file"
tc output compare_json_missing_folder fast 2 'nodir' compare "$T" --measured "$MEAS" --json "$W/nodir/x.json"
tc output compare_json_directory fast 2 'adir' compare "$T" --measured "$MEAS" --json "$D/adir"
tc output compare_json_empty fast 2 '--json' compare "$T" --measured "$MEAS" --json ''
tc output compare_plot_missing_folder fast 2 'nodir' compare "$T" --measured "$MEAS" --json "$W/c.json" --plot "$W/nodir/x.png"
tc output diagnose_json_missing_folder fast 2 'nodir' diagnose "$T" --measured "$MEAS" --json "$W/nodir/x.json"
tc output calibrate_json_missing_folder fast 2 'nodir' calibrate "$T" --measured "$MEAS" --json "$W/nodir/x.json"
tc output snapshot_out_missing_folder fast 2 'nodir' snapshot "$STATE" --out "$W/nodir/x.png"
tc output snapshot_out_directory fast 2 'adir' snapshot "$STATE" --out "$D/adir"
tc output snapshot_out_empty fast 2 '--out' snapshot "$STATE" --out ''
tc output bench_json_missing_folder fast 2 'nodir' bench --sizes 100 --threads 1 --steps 10 --kernel shearing --rolling blocked --json "$W/nodir/b.json"
tc output bench_json_directory fast 2 'adir' bench --sizes 100 --threads 1 --steps 10 --kernel shearing --rolling blocked --json "$D/adir"
if [ "$HAVE_PLOTS" = 1 ]; then tc output plot_out_is_file fast 2 'a_file' plot "$W/run0" --out "$D/a_file"
else skip_case output "this CLI has no plot command: plot_out_is_file is skipped"; fi
if [ "$HAVE_DEV" = 1 ]; then
  # Private device nodes stand for /dev/full and /dev/null: a writer that replaces its target
  # by a rename would otherwise replace the machine's /dev/full.
  DEVCHECK='want loss "the device node was replaced by a file" is_chardev "$DEVFULL"'
  DEVPREP='rm -f "$DEVFULL"; mkdev "$DEVFULL" 7'
  PREP='rm -f "$DEVNULL"; mkdev "$DEVNULL" 3' CHECK='want loss "the device node was replaced by a file" is_chardev "$DEVNULL"' \
    tc output run_out_device fast 2 'null' run "$T" --out "$DEVNULL"
  PREP=$DEVPREP CHECK=$DEVCHECK tc output compare_json_dev_full fast 2 'full' compare "$T" --measured "$MEAS" --json "$DEVFULL"
  PREP=$DEVPREP CHECK=$DEVCHECK tc output diagnose_json_dev_full fast 2 'full' diagnose "$T" --measured "$MEAS" --json "$DEVFULL"
  PREP=$DEVPREP CHECK=$DEVCHECK tc output calibrate_json_dev_full fast 2 'full' calibrate "$T" --measured "$MEAS" --json "$DEVFULL"
  PREP=$DEVPREP CHECK=$DEVCHECK tc output snapshot_out_dev_full fast 2 'full' snapshot "$STATE" --out "$DEVFULL" --size 64x48
  PREP=$DEVPREP CHECK=$DEVCHECK tc output compare_plot_dev_full fast 2 'full' compare "$T" --measured "$MEAS" --json "$W/c.json" --plot "$DEVFULL"
  PREP='rm -f "$DEVFULL"; mkdev "$DEVFULL" 7' CHECK=$DEVCHECK \
    tc output bench_json_dev_full fast 2 'full' bench --sizes 100 --threads 1 --steps 10 --kernel shearing --rolling blocked --json "$DEVFULL"
  PREP='rm -f "$DEVNULL"; mkdev "$DEVNULL" 3' CHECK='want loss "the device node was replaced by a file" is_chardev "$DEVNULL"' \
    tc output bench_json_dev_null fast 2 'null' bench --sizes 100 --threads 1 --steps 10 --kernel shearing --rolling blocked --json "$DEVNULL"
  eval "$DEVPREP"
else
  skip_case output "mknod not permitted: the /dev/full cases need a private device node"
fi

# Disk full: a small tmpfs in a private mount namespace. The run must fail (1), say which file,
# and leave a folder that says INCOMPLETE or holds no torn file.
diskfull() {   # diskfull SIZE FILL_KB COMMAND_ARGS... (inside: $M is the mount point)
  local size=$1 fill=$2
  shift 2
  mkdir -p "$C/mnt" "$C/after"
  CALL=$((${CALL:-0} + 1))
  echo "[tmpfs size=$size, $fill KiB used] $(quote "$CLI" "$@")" >"$C/cmd.$CALL"
  ERR=$C/err.$CALL OUTF=$C/out.$CALL
  M=$C/mnt CLI=$CLI FILL=$fill SNAP=$C/after SEED=${SEED_DIR:-} unshare -m bash -c '
    mount -t tmpfs -o size='"$size"' tmpfs "$M" || exit 99
    [ -n "$SEED" ] && cp -a "$SEED" "$M/seed"
    [ "$FILL" -gt 0 ] && head -c "${FILL}k" /dev/zero >"$M/filler" 2>/dev/null
    timeout -k 5 60 "$@" </dev/null
    rc=$?
    rm -f "$M/filler"
    cp -a "$M/." "$SNAP/"
    exit $rc' _ "$@" >"$OUTF" 2>"$ERR"
  RC=$?
  echo "$RC" >"$C/rc.$CALL"
  [ "$RC" = 99 ] && { problem setup "cannot mount a tmpfs"; return; }
  judge_call "$RC" "$ERR"
}
# A folder left by a failed write: INCOMPLETE, or every CSV/JSON in it whole.
folder_sane() {
  local dir=$1 f
  [ -e "$dir/INCOMPLETE" ] && return 0
  [ -d "$dir" ] || return 0
  for f in "$dir"/*.json; do [ -e "$f" ] && { json_ok "$f" || return 1; }; done
  [ -e "$dir/summary.json" ] || ! ls "$dir"/test_*.csv >/dev/null 2>&1
}
if [ "$HAVE_TMPFS" = 1 ]; then
  sc_df_run() {
    diskfull 100k 0 bash -c '"$CLI" run "$0" --out "$M/r" --quiet' "$T"
    want_rc 1
    want_err 'r/test_100kPa.*No space left'
    want loss "the folder neither says INCOMPLETE nor holds whole files" folder_sane "$C/after/r"
    want loss "temporary files were left behind" bash -c '! ls "$0"/after/r/*.tmp-* >/dev/null 2>&1' "$C"
  }
  sc output disk_full_run fast sc_df_run
  sc_df_run_full_at_start() {
    diskfull 64k 9999 bash -c '"$CLI" run "$0" --out "$M/r" --quiet' "$T"
    want_rc 1
    want_err 'r/INCOMPLETE.*No space left'
    want loss "the folder neither says INCOMPLETE nor holds whole files" folder_sane "$C/after/r"
  }
  sc output disk_full_run_at_start full sc_df_run_full_at_start
  sc_df_synth() {
    diskfull 16k 9999 bash -c '"$CLI" synth "$0" --noise 1 --out "$M/s"' "$T"
    want_rc 1
    want_err 's/.*No space left'
    want loss "a torn measurement CSV was left" bash -c 'for f in "$0"/after/s/*.csv; do [ -e "$f" ] || continue; "$1" measured "$f" >/dev/null 2>&1 || exit 1; done' "$C" "$CLI"
  }
  sc output disk_full_synth full sc_df_synth
  sc_df_compare() {
    diskfull 16k 9999 bash -c '"$CLI" compare "$0" --measured "$1" --json "$M/c.json"' "$T" "$MEAS"
    want_rc 1
    want_err 'c\.json.*No space left'
    want loss "a torn c.json was left" bash -c '[ ! -e "$0/after/c.json" ] || python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$0/after/c.json"' "$C"
  }
  sc output disk_full_compare full sc_df_compare
  sc_df_bench() {
    echo '{"runs": []}' >"$C/b.json"
    mkdir -p "$C/seed" && cp "$C/b.json" "$C/seed/b.json"
    SEED_DIR=$C/seed diskfull 16k 9999 bash -c '"$CLI" bench --sizes 100 --threads 1 --steps 10 --kernel shearing --rolling blocked --json "$M/seed/b.json"'
    want_rc 1
    want_err 'b\.json.*No space left'
    want loss "the earlier b.json was changed" cmp -s "$C/b.json" "$C/after/seed/b.json"
  }
  sc output disk_full_bench full sc_df_bench
  sc_df_sweep() {
    diskfull 48k 0 bash -c 'cp "$0" "$1" "$M/" && "$CLI" sweep "$M/sweep_a.json" --out "$M/sw" --quiet --no-plots' "$D/sweep_a.json" "$T"
    want_rc 1
    want_err 'sw/.*No space left'
    want loss "a stored case does not verify" bash -c 'cd "$0/after/sw" 2>/dev/null || exit 0; for r in cases/*/result.json; do [ -e "$r" ] || continue; python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$r" || exit 1; done' "$C"
  }
  sc output disk_full_sweep full sc_df_sweep
  sc_df_snapshot() {
    diskfull 16k 9999 bash -c '"$CLI" snapshot "$0" --out "$M/s.png" --size 640x480' "$STATE"
    want_rc 1
    want_err 's\.png.*(No space left|write)'
    want loss "a torn s.png was left" bash -c '[ ! -e "$0/after/s.png" ]' "$C"
  }
  sc output disk_full_snapshot full sc_df_snapshot
else
  skip_case output "no tmpfs in a private mount namespace: the disk-full cases are skipped"
fi

# ---------------------------------------------------------------------------------------------
# 8. Output-folder protection: a refused command leaves the earlier results as they were.
# ---------------------------------------------------------------------------------------------
# prot NAME TIER EXPECTED REGEX FOLDER_TO_COPY ARGS... ('@' in ARGS stands for the copy)
prot() {
  local name=$1 tier=$2 exp=$3 re=$4 src=$5
  shift 5
  local dst=$W/prot_$name args=() a
  for a in "$@"; do args+=("${a//@/$dst}"); done
  PREP="rm -rf '$dst'; cp -a '$src' '$dst'; snapshot_dir '$dst' x" \
    CHECK="want loss 'the earlier results changed' same_dir '$dst' x" \
    tc protect "$name" "$tier" "$exp" "$re" "${args[@]}"
}
prot run_other_config fast 2 '--force' "$W/run0" run "$D/tiny_b.json" --out @ --quiet
prot run_same_config fast 2 '--force' "$W/run0" run "$T" --out @ --quiet
prot synth_into_run fast 2 '--force' "$W/run0" synth "$T" --noise 1 --out @
prot run_into_synth_set fast 2 '--force' "$W/synth0" run "$T" --out @ --quiet
mkdir -p "$D/userdir" && echo "my notes" >"$D/userdir/notes.txt"
prot run_into_user_folder fast 2 '--force' "$D/userdir" run "$T" --out @ --quiet
prot synth_into_user_folder fast 2 '--force' "$D/userdir" synth "$T" --noise 1 --out @
mkdir -p "$D/incomplete" && cp -a "$W/run0/." "$D/incomplete/" && echo "interrupted" >"$D/incomplete/INCOMPLETE"
prot run_into_incomplete fast 2 '--force|INCOMPLETE|incomplete' "$D/incomplete" run "$T" --out @ --quiet
mkdir -p "$D/torn_run" && cp -a "$W/run0/." "$D/torn_run/" && truncate -s 100 "$D/torn_run/summary.json"
prot run_into_torn_run fast 2 '--force' "$D/torn_run" run "$T" --out @ --quiet
prot run_into_sweep fast 2 'sweep' "$W/sweep0" run "$T" --out @ --quiet
prot run_force_into_sweep fast 2 'sweep' "$W/sweep0" run "$T" --out @ --quiet --force
prot synth_into_sweep fast 2 'sweep' "$W/sweep0" synth "$T" --noise 1 --out @
prot synth_force_into_sweep fast 2 'sweep' "$W/sweep0" synth "$T" --noise 1 --out @ --force
prot sweep_again_without_resume fast 2 '--resume' "$W/sweep0" sweep "$D/sweep_a.json" --out @ --quiet --no-plots
prot other_sweep_with_resume fast 2 'another sweep' "$W/sweep0" sweep "$D/sweep_b.json" --out @ --resume --quiet --no-plots
prot other_sweep_without_resume fast 2 'another sweep' "$W/sweep0" sweep "$D/sweep_b.json" --out @ --quiet --no-plots
prot sweep_set_differs_with_resume fast 2 'another sweep' "$W/sweep0" sweep "$D/sweep_a.json" --out @ --resume --quiet --no-plots --set protocol.final_axial_strain_pct=0.4
prot sweep_into_run fast 2 '--force' "$W/run0" sweep "$D/sweep_a.json" --out @ --quiet --no-plots
prot sweep_into_user_folder fast 2 '--force' "$D/userdir" sweep "$D/sweep_a.json" --out @ --quiet --no-plots
mkdir -p "$D/torn_sweep" && cp -a "$W/sweep0/." "$D/torn_sweep/" && truncate -s 20 "$D/torn_sweep/sweep.json"
prot sweep_resume_torn_sweep_json fast 2 'sweep\.json|another sweep' "$D/torn_sweep" sweep "$D/sweep_a.json" --out @ --resume --quiet --no-plots
prot sweep_report_torn_sweep_json fast 2 'sweep\.json:[0-9]+:' "$D/torn_sweep" sweep-report @ --no-plots
# --force replaces the results of a run; the user's other files stay.
mkdir -p "$D/run_with_notes" && cp -a "$W/run0/." "$D/run_with_notes/" && echo "my notes" >"$D/run_with_notes/notes.txt"
PREP="rm -rf '$W/prot_force_keeps'; cp -a '$D/run_with_notes' '$W/prot_force_keeps'" \
  CHECK="want loss 'run --force removed or changed the user file notes.txt' cmp -s '$D/run_with_notes/notes.txt' '$W/prot_force_keeps/notes.txt'" \
  tc protect run_force_keeps_user_files fast 0 '' run "$D/tiny_b.json" --out "$W/prot_force_keeps" --force --quiet
# A config named like a run file, inside the folder it is run into with --force.
mkdir -p "$D/cfg_inside" && cp "$T" "$D/cfg_inside/config.json" && echo "my notes" >"$D/cfg_inside/notes.txt"
PREP="rm -rf '$W/prot_cfg_inside'; cp -a '$D/cfg_inside' '$W/prot_cfg_inside'" \
  CHECK="want loss 'the user file notes.txt was removed' test -e '$W/prot_cfg_inside/notes.txt'" \
  tc protect run_force_config_inside_folder full 0 '' run "$W/prot_cfg_inside/config.json" --out "$W/prot_cfg_inside" --force --quiet
# The name of a config must not let synth write outside its folder.
cfg escape_name.json '{
  "name": "../escaped",
  "grain_size": {"upscaling": 14},
  "protocol": {"confining_kPa": [100], "final_axial_strain_pct": 0.5, "preparation": "friction"}
}'
PREP="rm -rf '$W/synth_escape'" \
  CHECK="want loss 'synth wrote outside its --out folder' bash -c '[ -z \"\$(find \"$W/synth_escape\" -maxdepth 1 -type f)\" ]'" \
  tc protect synth_name_escapes_folder fast '0|2' '' synth "$D/escape_name.json" --noise 1 --out "$W/synth_escape/inner"
cfg newline_name.json '{
  "name": "two\nlines",
  "grain_size": {"upscaling": 14},
  "protocol": {"confining_kPa": [100], "final_axial_strain_pct": 0.5, "preparation": "friction"}
}'
sc_synth_newline() {
  rm -rf "$W/synth_newline"
  cli 30 synth "$D/newline_name.json" --noise 1 --out "$W/synth_newline"
  want_rc '0|2'
  if [ "$RC" = 0 ]; then
    local f
    for f in "$W"/synth_newline/*.csv; do
      cli 20 measured "$f"
      want_rc 0
      [ "$RC" = 0 ] || problem loss "synth wrote a set that measured cannot read back: $(head -1 "$ERR")"
    done
  fi
}
sc protect synth_name_with_newline full sc_synth_newline

# ---------------------------------------------------------------------------------------------
# 9. Interruptions
# ---------------------------------------------------------------------------------------------
# A run interrupted: afterwards the folder says INCOMPLETE or holds whole files, and a second
# run without --force is refused and changes nothing.
run_outcome_ok() {   # the folder after an interrupted run
  local dir=$1
  [ -e "$dir/INCOMPLETE" ] && return 0
  # no marker: the run must have finished: summary.json whole, every test CSV it names there
  [ -e "$dir/summary.json" ] && json_ok "$dir/summary.json" && ls "$dir"/test_*kPa.csv >/dev/null 2>&1 || return 1
  python3 - "$dir" <<'EOF'
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
for t in s.get("tests", []):
    p = os.path.join(d, "test_%dkPa.csv" % round(t["sigma3_kPa"]))
    if not os.path.exists(p) or os.path.getsize(p) == 0:
        sys.exit(1)
EOF
}
wait_for() {   # wait_for SECONDS TEST...: polls until the test holds
  local limit=$1 i=0
  shift
  while ! "$@" 2>/dev/null && [ "$i" -lt $((limit * 20)) ]; do sleep 0.05; i=$((i + 1)); done
}
interrupt_run() {   # interrupt_run SIGNAL DELAY [--force-over-run0]
  local sig=$1 delay=$2 dir=$W/int_${CASE_ID}
  rm -rf "$dir"
  [ "${3:-}" = over ] && cp -a "$W/run0" "$dir"
  cli_bg run "$D/slow.json" --out "$dir" --quiet --cores 1 ${3:+--force}
  wait_for 20 test -e "$dir/INCOMPLETE"
  sleep "$delay"
  kill -"$sig" "$PID" 2>/dev/null
  EXPECT_KILL=$([ "$sig" = KILL ] && echo 1 || echo 0) bg_wait 30
  case $sig in INT) want_rc '1|130' ;; TERM) want_rc '1|143' ;; KILL) want_rc '137|0' ;; esac
  want loss "after the interruption the folder neither says INCOMPLETE nor holds a whole run" run_outcome_ok "$dir"
  [ "${3:-}" = over ] && ! [ -e "$dir/INCOMPLETE" ] &&
    want loss "the interrupted --force run left the earlier run's results looking complete" \
      bash -c 'grep -q "\"slow\"" "$0/summary.json"' "$dir"
  snapshot_dir "$dir" x
  cli 20 run "$D/slow.json" --out "$dir" --quiet
  want_rc 2
  want_err '--force'
  want loss "the refused re-run changed the interrupted folder" same_dir "$dir" x
}
i=0
for spec in "INT 0.3" "INT 1.5" "INT 3" "TERM 0.5" "TERM 2.5" "KILL 0.5" "KILL 2" "KILL 4" "INT 0 over" "KILL 1 over"; do
  i=$((i + 1))
  set -- $spec
  eval "sc_int_$i() { CASE_ID=$i; interrupt_run $1 $2 ${3:-}; }"
  tier=full
  [ "$i" = 6 ] && tier=fast
  sc interrupt "run_${1}_after_${2}s${3:+_force_over_earlier}" "$tier" "sc_int_$i"
done
stored_count() { find "$1/cases" -name result.json 2>/dev/null | wc -l; }
stored_at_least() { [ "$(stored_count "$1")" -ge "$2" ]; }
interrupt_sweep() {   # interrupt_sweep SIGNAL MIN_STORED
  local sig=$1 min=$2 dir=$W/intsw_$1_$2
  rm -rf "$dir"
  cli_bg sweep "$D/sweep_a.json" --out "$dir" --quiet --no-plots --cores 1
  if [ "$min" -gt 0 ]; then wait_for 60 stored_at_least "$dir" "$min"; else wait_for 20 test -e "$dir/sweep.json"; sleep 0.3; fi
  kill -"$sig" "$PID" 2>/dev/null
  EXPECT_KILL=$([ "$sig" = KILL ] && echo 1 || echo 0) bg_wait 30
  want_rc '1|130|143|137|0'
  local before
  before=$(stored_count "$dir")
  cli 30 sweep "$D/sweep_a.json" --out "$dir" --list
  want_rc 0
  local listed
  listed=$(grep -c ',ok,' "$OUTF")
  [ "$listed" = "$before" ] || problem loss "sweep --list shows $listed stored cases, $before result.json files are there"
  cli 120 sweep "$D/sweep_a.json" --out "$dir" --resume --no-plots
  want_rc 0
  want loss "the resumed sweep's results.csv differs from the uninterrupted one" cmp -s "$W/sweep0/results.csv" "$dir/results.csv"
}
sc_sweep_kill1() { interrupt_sweep KILL 1; }
sc_sweep_int1() { interrupt_sweep INT 1; }
sc_sweep_term0() { interrupt_sweep TERM 0; }
sc_sweep_kill2() { interrupt_sweep KILL 2; }
sc interrupt sweep_KILL_after_1_case fast sc_sweep_kill1
sc interrupt sweep_INT_after_1_case full sc_sweep_int1
sc interrupt sweep_TERM_before_any_case full sc_sweep_term0
sc interrupt sweep_KILL_after_2_cases full sc_sweep_kill2
interrupt_bench() {   # bench --json interrupted: the earlier JSON stays whole and unchanged
  local sig=$1 dir=$W/intbench_$1
  rm -rf "$dir" && mkdir -p "$dir"
  echo '{"runs": []}' >"$dir/b.json"
  snapshot_dir "$dir" x
  cli_bg bench --sizes 100 --threads 1 --steps 100000000 --kernel shearing --rolling blocked --json "$dir/b.json"
  sleep 1.5
  kill -"$sig" "$PID" 2>/dev/null
  EXPECT_KILL=$([ "$sig" = KILL ] && echo 1 || echo 0) bg_wait 20
  want_rc '1|130|143|137'
  want loss "the interrupted bench changed or tore b.json" same_dir "$dir" x
}
sc_bench_int() { interrupt_bench INT; }
sc_bench_term() { interrupt_bench TERM; }
sc_bench_kill() { interrupt_bench KILL; }
sc interrupt bench_json_INT fast sc_bench_int
sc interrupt bench_json_TERM full sc_bench_term
sc interrupt bench_json_KILL full sc_bench_kill
interrupt_synth() {
  local dir=$W/intsynth
  rm -rf "$dir"
  cli_bg synth "$D/slow.json" --noise 1 --out "$dir" --cores 1
  sleep 1.5
  kill -KILL "$PID" 2>/dev/null
  EXPECT_KILL=1 bg_wait 20
  want loss "the killed synth left a folder that neither says INCOMPLETE nor is empty" \
    bash -c '[ -e "$0/INCOMPLETE" ] || [ -z "$(ls -A "$0" 2>/dev/null)" ]' "$dir"
  if [ -n "$(ls -A "$dir" 2>/dev/null)" ]; then   # something was left: a second synth must not take it over
    snapshot_dir "$dir" x
    cli 20 synth "$D/slow.json" --noise 1 --out "$dir"
    want_rc 2
    want_err '--force'
    want loss "the refused synth changed the folder" same_dir "$dir" x
  fi
}
sc interrupt synth_KILL full interrupt_synth
interrupt_compare() {   # compare killed while it simulates: the earlier JSON stays
  local dir=$W/intcompare
  rm -rf "$dir" && mkdir -p "$dir"
  echo '{"earlier": true}' >"$dir/c.json"
  snapshot_dir "$dir" x
  cli_bg compare "$D/slow.json" --measured "$MEAS" --json "$dir/c.json" --cores 1
  sleep 1.5
  kill -TERM "$PID" 2>/dev/null
  bg_wait 20
  want_rc '1|143'
  want loss "the interrupted compare changed c.json" same_dir "$dir" x
}
sc interrupt compare_TERM full interrupt_compare

# ---------------------------------------------------------------------------------------------
# 10. Damaged stored results of a sweep: a torn case is not used, it is run again.
# ---------------------------------------------------------------------------------------------
damaged() {   # damaged NAME MUTATION (bash, in the copied sweep folder)
  local dir=$W/dmg_$1
  rm -rf "$dir" && cp -a "$W/sweep0" "$dir"
  local victim
  victim=$(ls "$dir/cases" | head -1)
  (cd "$dir/cases/$victim" && eval "$2")
  cli 30 sweep "$D/sweep_a.json" --out "$dir" --list
  want_rc 0
  grep -q "$victim,no," "$OUTF" || problem loss "sweep --list does not show the damaged case $victim as not stored: $(grep "$victim" "$OUTF")"
  cli 120 sweep "$D/sweep_a.json" --out "$dir" --resume --no-plots
  want_rc 0
  grep -q '3 already done' "$ERR" || problem loss "the resume did not run the damaged case again: $(grep -m1 'already done' "$ERR")"
  want loss "results.csv after the resume differs from the undamaged sweep" cmp -s "$W/sweep0/results.csv" "$dir/results.csv"
}
sc_dmg_summary() { damaged summary 'truncate -s 100 summary.json'; }
sc_dmg_csv() { damaged csv 'f=$(ls test_*.csv | head -1); truncate -s $(($(stat -c %s "$f") / 2)) "$f"'; }
sc_dmg_csv_edit() { damaged csv_edit 'f=$(ls test_*.csv | head -1); sed -i "5s/[0-9]/7/" "$f"'; }
sc_dmg_result_missing() { damaged result_missing 'rm result.json'; }
sc_dmg_result_garbage() { damaged result_garbage 'head -c 300 /dev/urandom >result.json'; }
sc_dmg_result_torn() { damaged result_torn 'truncate -s 50 result.json'; }
sc_dmg_summary_missing() { damaged summary_missing 'rm summary.json'; }
sc_dmg_result_foreign() { damaged result_foreign 'sed -i "s/\"hash\": \"[0-9a-f]*\"/\"hash\": \"0000000000000000\"/" result.json'; }
sc damaged truncated_summary fast sc_dmg_summary
sc damaged truncated_csv full sc_dmg_csv
sc damaged edited_csv full sc_dmg_csv_edit
sc damaged result_json_missing full sc_dmg_result_missing
sc damaged result_json_garbage full sc_dmg_result_garbage
sc damaged result_json_torn full sc_dmg_result_torn
sc damaged summary_missing full sc_dmg_summary_missing
sc damaged result_json_foreign_hash full sc_dmg_result_foreign
sc_dmg_cases_file() {
  local dir=$W/dmg_cases_file
  rm -rf "$dir" && cp -a "$W/sweep0" "$dir"
  rm -rf "$dir/cases" && echo x >"$dir/cases"
  cli 30 sweep "$D/sweep_a.json" --out "$dir" --resume --no-plots --quiet
  want_rc '1|2'
  want_err 'cases'
}
sc damaged cases_folder_is_a_file full sc_dmg_cases_file
sc_dmg_report() {
  local dir=$W/dmg_report
  rm -rf "$dir" && cp -a "$W/sweep0" "$dir"
  local victim
  victim=$(ls "$dir/cases" | head -1)
  truncate -s 100 "$dir/cases/$victim/summary.json"
  cli 30 sweep-report "$dir" --no-plots
  want_rc 0
  grep -q "^[0-9]*,$victim," "$dir/results.csv" && problem loss "sweep-report put the damaged case $victim in results.csv"
  grep -q '3/4 cases' "$OUTF" || problem vague "sweep-report does not count 3/4 stored cases: $(head -1 "$OUTF")"
}
sc damaged sweep_report_skips_torn_case fast sc_dmg_report
sc_dmg_run_plot() {
  local dir=$W/dmg_run_plot
  rm -rf "$dir" && cp -a "$W/run0" "$dir"
  truncate -s $(($(stat -c %s "$dir/test_100kPa.csv") / 2)) "$dir/test_100kPa.csv"
  echo "garbage,row" >>"$dir/test_100kPa.csv"
  cli 30 plot "$dir" --out "$W/dmg_run_plot_png"
  want_rc 2
  want_err 'test_100kPa\.csv:[0-9]+'
}
if [ "$HAVE_PLOTS" = 1 ]; then sc damaged run_csv_torn_plot fast sc_dmg_run_plot
else skip_case damaged "this CLI has no plot command: run_csv_torn_plot is skipped"; fi
sc_dmg_run_band() {
  local dir=$W/dmg_run_band
  rm -rf "$dir" && cp -a "$W/run0" "$dir"
  truncate -s $(($(stat -c %s "$STATE") * 9 / 10)) "$dir/test_100kPa_particles.vtp"
  cli 30 band "$dir/test_100kPa_particles.vtp"
  want_rc 2
  want_err 'test_100kPa_particles\.vtp'
}
sc damaged run_state_torn_band fast sc_dmg_run_band

# ---------------------------------------------------------------------------------------------
# Summary
# ---------------------------------------------------------------------------------------------
PASSED=0
for c in "${CAT_ORDER[@]}"; do PASSED=$((PASSED + CAT_P[$c])); done
NFAILED=${#FAILED[@]}
echo
echo "per category (passed/cases):"
for c in "${CAT_ORDER[@]}"; do printf '  %-10s %3d/%-3d\n' "$c" "${CAT_P[$c]}" "${CAT_N[$c]}"; done
[ "$SKIPPED" -gt 0 ] && echo "  ($SKIPPED group(s) skipped: see 'skip' lines above)"
if [ "$NFAILED" -gt 0 ]; then
  echo
  echo "failures:"
  for c in "${FAILED[@]}"; do
    base=$(basename "$c")
    kinds=$(cut -d'|' -f1 "$c/problems" | sort -u | paste -sd, -)
    echo "--- ${base#*-} [$kinds]"
    # per call: its problems, then the command, its exit code and the head of its stderr
    for call in $(cut -d'|' -f2 "$c/problems" | uniq); do
      grep "^[^|]*|$call|" "$c/problems" | while IFS='|' read -r kind _ msg; do echo "    $kind: $msg"; done
      if [ "$call" != 0 ] && [ -e "$c/cmd.$call" ]; then
        echo "      command: $(cat "$c/cmd.$call")"
        echo "      exit code: $(cat "$c/rc.$call" 2>/dev/null)"
        if [ -s "$c/err.$call" ]; then
          sed 's/\x1b\[[0-9;]*m//g' "$c/err.$call" | grep -v '^[[:space:]]*$' | head -3 | cut -c1-300 | sed 's/^/      stderr: /'
        fi
      fi
    done
  done
fi
if [ "$(md5sum <"$CLI" 2>/dev/null)" != "$CLI_SUM" ]; then
  echo
  echo "WARNING: $CLI changed while the corpus ran (a rebuild?): the results mix two builds; run it again."
fi
if [ "$NFAILED" -gt 0 ]; then
  echo
  echo "failed cases by kind of defect (a case may show several):"
  for c in "${FAILED[@]}"; do cut -d'|' -f1 "$c/problems" | sort -u; done | sort | uniq -c | sort -rn | sed 's/^/  /'
fi
echo
echo "$NCASES cases: $PASSED passed, $NFAILED failed ($MODE, $(($(date +%s) - START)) s; details in $L)"
[ "$NFAILED" -eq 0 ]
