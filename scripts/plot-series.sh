#!/usr/bin/env bash
# Plots q and eps_v against eps_a for every test of a run folder into RUN/curves.png, with
# gnuplot (Debian: gnuplot-nox). Usage: scripts/plot-series.sh out/hai-duong-paper [title]
set -euo pipefail
run=${1:?usage: plot-series.sh RUN_DIR [title]}
title=${2:-$(basename "$run")}
command -v gnuplot >/dev/null || { echo "needs gnuplot (apt-get install --no-install-recommends gnuplot-nox)" >&2; exit 1; }
files=("$run"/test_*kPa.csv)
[ -e "${files[0]}" ] || { echo "$run: no test_*kPa.csv files" >&2; exit 1; }
q="" ; v=""
for f in $(ls "$run"/test_*kPa.csv | sort -t_ -k2 -n); do
  label=$(basename "$f" .csv | sed 's/test_//; s/kPa/ kPa/')
  q+="'$f' using 1:2 with lines lw 2 title 'sigma3 = $label', "
  v+="'$f' using 1:3 with lines lw 2 title 'sigma3 = $label', "
done
gnuplot <<GP
set terminal pngcairo size 1200,480 font ",11"
set output "$run/curves.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 1,2 title "$title"
set xlabel "axial strain eps_a [%]"; set ylabel "deviatoric stress q [kPa]"; set grid
set key left top
plot ${q%, }
set ylabel "volumetric strain eps_v [%] (compression +)"
set key left bottom
plot ${v%, }
unset multiplot
GP
echo "wrote $run/curves.png"
