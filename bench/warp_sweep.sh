#!/usr/bin/env bash
# The forward warp's figures for bench/RESULTS.md (issue 17): quality against the mesh on
# every sample model (paper, fast and warp), and speed against fast at four sizes, 642 and
# 2562 cameras, one and two threads; 3: the GLES warp (quality on every model, speed beside
# GLES fast and the CPU warp in the same rounds). One JSON line per measurement on stdout;
# light fields go to a scratch folder (kept, so that a second run skips the acquisitions).
#   bash bench/warp_sweep.sh [scratch-dir] > warp_sweep.jsonl
# SECTIONS="1 2" runs only those parts (default: 1 and 2; 3 needs GLES).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
lfr=${LFR:-build/release/tools/lfr}
data=../shared/data/models
work=${1:-/tmp/lfr-warp-sweep}
mkdir -p "$work"
models="banana/banana.obj cup/textured-0008192.obj duck/duck.obj pan/pan_tefal.obj spot/spot_triangulated.obj ycb_banana/textured_simple_reoriented.obj ycb_scissors/textured_simple_reoriented.obj"

tag() { sed "s/^{/{\"model\":\"$1\",\"sweep\":\"$2\",/"; }
acquire() {  # model-path cameras out
  [ -s "$3" ] || $lfr acquire --model "$data/$1" --cameras "$2" --res 256 --out "$3" --json >/dev/null 2>&1
}
sections=${SECTIONS:-1 2}
want() { [[ " $sections " == *" $1 "* ]]; }

# 1. Quality: every model, 642 cameras, 256x256 maps, 20 random views at 128x128.
want 1 && for m in $models; do
  name=${m%%/*}
  acquire "$m" 642 "$work/$name.lf"
  for mode in paper fast warp; do
    $lfr lf-quality --model "$data/$m" --lf "$work/$name.lf" --views 20 --mode "$mode" --json 2>/dev/null | tag "$name" quality
  done
done

# 2. Speed: the duck, fast and warp in the same rounds.
if want 2; then
  acquire duck/duck.obj 642 "$work/duck.lf"
  acquire duck/duck.obj 2562 "$work/duck2562.lf"
  for lf in duck duck2562; do
    for size in 32x32 64x64 128x128 256x256; do
      for threads in 1 2; do
        for mode in fast warp; do
          views=300
          [ "$size" = 256x256 ] && [ "$mode" = fast ] && views=200
          $lfr bench render --lf "$work/$lf.lf" --mode $mode --size $size --threads $threads --views $views --json | tag "$lf" speed
        done
      done
    done
  done
fi

# 3. GLES: the warp's quality on every model, then its speed beside GLES fast and the CPU warp
# (one thread), in the same rounds.
if want 3; then
  for m in $models; do
    name=${m%%/*}
    acquire "$m" 642 "$work/$name.lf"
    for mode in fast warp; do
      $lfr lf-quality --model "$data/$m" --lf "$work/$name.lf" --views 20 --mode "$mode" --backend gles --json 2>/dev/null | tag "$name" gles-quality
    done
  done
  # (2562 cameras too: where the driver has fewer array layers than cameras, llvmpipe's 2,048,
  # the renderer tiles several maps to a layer.)
  acquire duck/duck.obj 2562 "$work/duck2562.lf"
  for lf in duck duck2562; do
    for size in 32x32 64x64 128x128 256x256; do
      for run in "gles fast" "gles warp" "cpu warp"; do
        set -- $run
        $lfr bench render --lf "$work/$lf.lf" --backend "$1" --mode "$2" --size $size --views 300 --json | tag "$lf" gles-speed
      done
    done
  done
fi
