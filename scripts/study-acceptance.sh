#!/usr/bin/env bash
# The diagnosis's acceptance study (docs/measurements-and-diagnosis.md, "The acceptance study"):
# truths on other packings and a finer specimen, with G and mu away from the start, diagnosed by
# the baseline model; hit and false-alarm rates, strengths, the error with and without the
# effect. Usage: scripts/study-acceptance.sh [--out DIR] [--seeds 11,12,13] [--cases a,b] [--jobs 2]
# (all 11 cases on 3 seeds: about 2 hours on 2 cores; resumable). --help lists the options.
set -euo pipefail
exec python3 "$(dirname "$0")/acceptance_study.py" "$@"
