#!/usr/bin/env bash
# Light-field quality and speed figures for bench/RESULTS.md (issue 3). Writes one JSON line
# per measurement to stdout; light fields go to a scratch folder.
#   bash bench/lf_quality_sweep.sh [scratch-dir] > sweep.jsonl
# SECTIONS="1 4" runs only those parts (default: all).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
lfr=${LFR:-build/release/tools/lfr}  # LFR=copy: keep measuring while the tree rebuilds
data=../shared/data/models
work=${1:-/tmp/lfr-sweep}
mkdir -p "$work"
models="banana/banana.obj cup/textured-0008192.obj duck/duck.obj pan/pan_tefal.obj spot/spot_triangulated.obj ycb_banana/textured_simple_reoriented.obj ycb_scissors/textured_simple_reoriented.obj"

tag() { sed "s/^{/{\"model\":\"$1\",\"sweep\":\"$2\",/"; }
sections=${SECTIONS:-1 2 3 4}
want() { [[ " $sections " == *" $1 "* ]]; }

# 1. Every model at the paper's setting: 642 cameras, 256x256 maps, all three modes.
want 1 && for m in $models; do
  name=${m%%/*}
  $lfr acquire --model "$data/$m" --cameras 642 --res 256 --out "$work/$name.lf" --json 2>/dev/null | tag "$name" acquire
  for mode in naive paper fast; do
    $lfr lf-quality --model "$data/$m" --lf "$work/$name.lf" --views 20 --mode "$mode" --json | tag "$name" models
  done
done

# 2. Where the limit is: map resolution and camera count (duck, fast and paper).
want 2 && for cams in 162 642 2562; do
  for res in 128 256 512; do
    # 2562 x 512 is 3.4 GB raw: stored as bc1_bc4 (672 MB), which costs 0.3 dB in fast mode.
    codec=raw
    [ "$cams" = 2562 ] && [ "$res" = 512 ] && codec=bc1_bc4
    $lfr acquire --model "$data/duck/duck.obj" --cameras $cams --res $res --codec $codec --out "$work/duck_${cams}_$res.lf" --json 2>/dev/null | tag duck acquire
    for mode in paper fast; do
      $lfr lf-quality --model "$data/duck/duck.obj" --lf "$work/duck_${cams}_$res.lf" --views 20 --mode $mode --json | sed "s/^{/{\"codec\":\"$codec\",/" | tag duck "cameras_res"
    done
    rm -f "$work/duck_${cams}_$res.lf"
  done
done

# 3. The camera sphere's radius (in object radii), at 642 cameras and 256x256.
want 3 && for dist in 1.5 2 3 4; do
  $lfr acquire --model "$data/duck/duck.obj" --cameras 642 --res 256 --camera-distance $dist --out "$work/duck_d$dist.lf" --json 2>/dev/null | tag duck acquire
  for mode in paper fast; do
    $lfr lf-quality --model "$data/duck/duck.obj" --lf "$work/duck_d$dist.lf" --views 20 --mode $mode --json | sed "s/^{/{\"camera_distance\":$dist,/" | tag duck camera_distance
  done
  rm -f "$work/duck_d$dist.lf"
done

# 4. Codecs: every model, 642 cameras, 256x256, the paper's dxt3 against bc1_bc4 (raw: part 1).
want 4 && for m in $models; do
  name=${m%%/*}
  for codec in dxt3 bc1_bc4; do
    $lfr acquire --model "$data/$m" --cameras 642 --res 256 --codec $codec --out "$work/${name}_$codec.lf" --json 2>/dev/null | tag "$name" acquire
    for mode in paper fast; do
      $lfr lf-quality --model "$data/$m" --lf "$work/${name}_$codec.lf" --views 20 --mode $mode --json | sed "s/^{/{\"codec\":\"$codec\",/" | tag "$name" codecs
    done
    rm -f "$work/${name}_$codec.lf"
  done
done
true
