#!/usr/bin/env bash
# Block-coded maps kept in their blocks (issue 17): resident memory, start and speed of the
# duck (642 cameras of 256x256) per codec, backend and maps in memory (the default: bc1_bc4,
# and etc2_eac on the CPU, sampled in their blocks; --decoded-maps: decoded at start), fast
# (and on the CPU paper, the mode that probes depth most) at 128x128, three fresh processes
# each. One JSON line each.
#   bash bench/maps_memory_sweep.sh [dir with duck_raw.lf duck_bc1_bc4.lf duck_etc2_eac.lf]
# (bench/codec_sweep.sh makes those files, in its scratch folder, the default here).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
lfr=${LFR:-build/release/tools/lfr}
work=${1:-/tmp/lfr-codecs}
tag() { sed "s/^{/{\"maps\":\"$1\",\"sweep\":\"maps_memory\",\"run\":$2,/"; }
for codec in raw bc1_bc4 etc2_eac; do
  for backend in cpu gles; do
    modes="fast"
    [ "$backend" = cpu ] && modes="fast paper"
    for mode in $modes; do
      for maps in blocks decoded; do
        flag=""
        [ "$maps" = decoded ] && flag=--decoded-maps
        # raw keeps no blocks, nor does GLES etc2_eac's depth: one row of them is enough.
        if [ "$maps" = decoded ] && { [ "$codec" = raw ] ||
          { [ "$codec" = etc2_eac ] && [ "$backend" = gles ]; }; }; then
          continue
        fi
        for run in 1 2 3; do
          $lfr bench render --lf "$work/duck_$codec.lf" --backend "$backend" --mode "$mode" \
            --views 200 $flag --json | tag "$maps" "$run"
        done
      done
    done
  done
done
