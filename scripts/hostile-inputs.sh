#!/usr/bin/env bash
# Runs the whole hostile-input corpus (tests/cli/hostile) against build/app/triaxlab-cli and
# prints the counts; exit code 1 when a case fails.
# usage (from the repository root): bash scripts/hostile-inputs.sh [fast|full] [OUT_DIR]
set -u
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=${1:-full}
out=${2:-${TMPDIR:-/tmp}/triaxlab-hostile-$mode}
exec bash "$root/tests/cli/hostile/hostile_check.sh" "$root/build/app/triaxlab-cli" "$root" "$out" "$mode"
