#!/usr/bin/env bash
# The block codecs side by side (issue 17): for every sample model at 642 cameras of 256x256,
# each codec's file size, encoding time and `fast` PSNR against the mesh; then the start and
# resident memory of one light field per codec on the CPU and on GLES. One JSON line each.
#   bash bench/codec_sweep.sh [scratch-dir] > codec_sweep.jsonl
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
lfr=${LFR:-build/release/tools/lfr}  # LFR=copy: keep measuring while the tree rebuilds
data=../shared/data/models
work=${1:-/tmp/lfr-codecs}
mkdir -p "$work"
models="banana/banana.obj cup/textured-0008192.obj duck/duck.obj pan/pan_tefal.obj spot/spot_triangulated.obj ycb_banana/textured_simple_reoriented.obj ycb_scissors/textured_simple_reoriented.obj"
tag() { sed "s/^{/{\"model\":\"$1\",\"codec\":\"$2\",\"sweep\":\"$3\",/"; }
for m in $models; do
  name=${m%%/*}
  for codec in raw bc1_bc4 etc2_eac; do
    f="$work/${name}_$codec.lf"
    $lfr acquire --model "$data/$m" --codec "$codec" --out "$f" --json 2>/dev/null | tag "$name" "$codec" acquire
    $lfr lf-quality --model "$data/$m" --lf "$f" --views 20 --mode fast --json | tag "$name" "$codec" quality
  done
done
# Start and memory: each backend a fresh process (bench render opens the file itself).
for codec in raw bc1_bc4 etc2_eac; do
  for backend in cpu gles; do
    for run in 1 2 3; do
      $lfr bench render --lf "$work/duck_$codec.lf" --backend "$backend" --views 200 --json |
        tag duck "$codec" "start$run"
    done
  done
done
