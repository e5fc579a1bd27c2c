#!/usr/bin/env bash
# lfr.sh: the one entry point. See README.md.
#   ./lfr.sh deps            install the Debian 12 packages the build needs (only missing ones)
#   ./lfr.sh build [preset]  deps + configure + build (default preset: release), incremental
#   ./lfr.sh test [preset]   deps + build + every test through ctest; exits with ctest's status
#   ./lfr.sh lint            clang-format check of all C++ files, clang-tidy over the rooms and tools
#   ./lfr.sh fuzz [seconds]  build the libFuzzer targets (clang) and run each for N s (default 60)
#   ./lfr.sh demo [folder]   the main job: three objects through the onboard pipeline for 10 s at
#                            30 fps on the simulated rig, a report folder (default demo-report)
#   ./lfr.sh bench           the long measurements: the soak scenario, 100,000 frames
#   ./lfr.sh ci              what CI runs (.ci/run, with CI=true): every stage, times at the end
# Presets: release, debug, minimal, asan, tsan, aarch64, fuzz (see CMakePresets.json).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")"

# Build: compiler, CMake, Ninja, GoogleTest sources, Google Benchmark, pkg-config, git
# (revision), file (archive checks), toml++ (the onboard configuration, header-only).
packages_build=(build-essential cmake ninja-build pkg-config git file googletest libbenchmark-dev libglm-dev
  libtomlplusplus-dev ccache mold)
# Optional parts (each also has a CMake option; see README).
packages_parts=(libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  libaravis-dev libusb-1.0-0-dev libgpiod-dev)
# The USB backend's tests: an emulated device (umockdev-wrapper and its library).
packages_test=(umockdev libumockdev-dev)
# Offline tools: the lfr program.
packages_tools=(libopencv-dev libassimp-dev libcli11-dev nlohmann-json3-dev libsquish-dev)
# The aarch64 cross build and its tests under emulation.
packages_cross=(g++-aarch64-linux-gnu qemu-user)
# Lint, and fuzzing with clang's libFuzzer.
packages_lint=(clang-format clang-tidy clang libclang-rt-14-dev)

say() { printf 'lfr: %s\n' "$*" >&2; }

# The compiler cache (see cmake/LfrCompilerCache.cmake): paths under the repository root are
# hashed as relative ones and the build folder is not hashed, so another clone of the same
# sources (CI's fresh one) hits what this one compiled. The user's own settings win.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-20G}"

usage() {
  sed -n '2,13s/^# \{0,1\}//p' "$0"
}

as_root() {
  if [ "$(id -u)" -eq 0 ]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1; then
    sudo "$@"
  else
    say "need root to install packages, and sudo is not available: run as root: $*"
    exit 1
  fi
}

installed() {
  dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null | grep -qx installed
}

cmd_deps() {
  local wanted=("${packages_build[@]}" "${packages_parts[@]}" "${packages_test[@]}" "${packages_tools[@]}" "${packages_cross[@]}" "${packages_lint[@]}")
  local missing=()
  local p
  for p in "${wanted[@]}"; do
    installed "$p" || missing+=("$p")
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    say "all ${#wanted[@]} required Debian packages are installed"
    return 0
  fi
  say "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  say "installed: ${missing[*]}"
}

known_preset() {
  case "$1" in
    release | debug | minimal | asan | tsan | aarch64 | fuzz) return 0 ;;
    *) say "unknown preset '$1' (release, debug, minimal, asan, tsan, aarch64, fuzz)"; exit 2 ;;
  esac
}

cmd_build() {
  local preset="${1:-release}"
  known_preset "$preset"
  cmd_deps
  # Configure once, and again when the presets changed since (ninja re-runs CMake for a
  # changed CMakeLists.txt, but a preset's cache variables reach the cache only through
  # `cmake --preset`); an interrupted or failed configure leaves no build.ninja and is redone.
  if [ ! -f "build/$preset/build.ninja" ] || [ CMakePresets.json -nt "build/$preset/CMakeCache.txt" ]; then
    cmake --preset "$preset"
  fi
  # Ninja re-runs CMake by itself when a CMakeLists.txt changes.
  cmake --build --preset "$preset"
}

cmd_test() {
  local preset="${1:-release}"
  cmd_build "$preset"
  local rc=0
  ctest --preset "$preset" || rc=$?
  return "$rc"
}

# No result dropped by a cast. expected<> is [[nodiscard]], so -Werror already fails a call
# whose error is ignored outright; what is left is the cast to void, which says "I know" and
# hides the error all the same. clang-tidy cannot see it on Debian 12 (its
# bugprone-unused-return-value learnt CheckedReturnTypes in 17 and to flag casts in 18), so
# this looks for a cast to void of a call, in every C++ file but the fuzz targets (whose
# point is to call and drop). A panic test evaluates an expression on purpose: allowed.
check_dropped_results() {
  local found
  found=$(git ls-files '*.cpp' '*.hpp' ':!tests/fuzz/*' |
    xargs grep -nP '(\(void\)|static_cast<void>\()\s*[*&]?[A-Za-z_][\w:.>\-\[\]]*(<[^;]*>)?\s*\(' |
    grep -vP 'EXPECT_PANIC|EXPECT_DEATH|ASSERT_DEATH' || true)
  if [ -n "$found" ]; then
    printf '%s\n' "$found" >&2
    say "lint: results dropped by a cast to void (handle the error, or assert what cannot fail)"
    return 1
  fi
  say "no result dropped by a cast"
}

cmd_lint() {
  check_dropped_results
  cmd_build release
  local sources
  mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
  say "clang-format: ${#sources[@]} files"
  clang-format --dry-run --Werror "${sources[@]}"
  mapfile -t sources < <(git ls-files 'platform/src/*.cpp' 'hal/src/*.cpp' 'lf/src/*.cpp' 'recog/src/*.cpp' 'tools/src/*.cpp')
  # Units found clean before and unchanged since (cmake/LfrTidyCache.cmake) are not run again.
  local cache="${LFR_TIDY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/lfr/clang-tidy}"
  local work
  work=$(mktemp -d)
  local jobs i pids=()
  jobs=$(nproc)
  for ((i = 0; i < jobs; i++)); do
    printf '%s\n' "${sources[@]}" | awk -v n="$jobs" -v k="$i" 'NR % n == k' > "$work/list.$i"
    cmake -DMODE=check -DBUILD=build/release -DROOT="$PWD" -DCACHE="$cache" -DLIST="$work/list.$i" \
      -DTIDY=clang-tidy -DOUT="$work/todo.$i" -P cmake/LfrTidyCache.cmake &
    pids+=($!)
  done
  for i in "${pids[@]}"; do
    wait "$i" || { say "lint: the clang-tidy cache check failed"; exit 1; }
  done
  local pending
  mapfile -t pending < <(cat "$work"/todo.*)
  say "clang-tidy: ${#pending[@]} of ${#sources[@]} translation units (and the headers they include); the rest are unchanged since found clean"
  if [ "${#pending[@]}" -gt 0 ]; then
    # One clang-tidy per core, a few files each (it is the slowest part of CI); xargs fails
    # when any of them does.
    printf '%s\0' "${pending[@]}" |
      xargs -0 -n 4 -P "$jobs" clang-tidy -p build/release --quiet \
        2> >(grep -v ' warnings generated\.$' >&2)
    printf '%s\n' "${pending[@]}" > "$work/clean"
    cmake -DMODE=store -DCACHE="$cache" -DLIST="$work/clean" -P cmake/LfrTidyCache.cmake
  fi
  rm -rf "$work"
  say "lint clean"
}

cmd_fuzz() {
  local seconds="${1:-60}"
  case "$seconds" in
    '' | *[!0-9]*) say "fuzz: seconds must be a whole number, not '$seconds'"; exit 2 ;;
  esac
  cmd_build fuzz
  local fuzzers
  mapfile -t fuzzers < <(find build/fuzz/tests/fuzz -maxdepth 1 -type f -name 'lfr_fuzz_*' ! -name 'lfr_fuzz_make_seeds' | sort)
  [ "${#fuzzers[@]}" -gt 0 ] || { say "fuzz: no fuzz targets were built"; exit 1; }
  # As many targets at a time as there are cores, each for the whole `seconds` (its log kept,
  # shown when it finds something); a finding fails the run once its batch has finished.
  local jobs failed=0 first i name corpus
  jobs=$(nproc)
  for ((first = 0; first < ${#fuzzers[@]}; first += jobs)); do
    local -a pids=() names=()
    for ((i = first; i < first + jobs && i < ${#fuzzers[@]}; i++)); do
      name=$(basename "${fuzzers[$i]}")
      corpus="build/fuzz/corpus/$name"
      mkdir -p "$corpus"
      build/fuzz/tests/fuzz/lfr_fuzz_make_seeds "$corpus"
      say "fuzz: $name for ${seconds}s"
      "${fuzzers[$i]}" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 \
        "$corpus" > "build/fuzz/$name.log" 2>&1 &
      pids+=($!)
      names+=("$name")
    done
    for i in "${!pids[@]}"; do
      if wait "${pids[$i]}"; then
        grep -E '^stat::number_of_executed_units' "build/fuzz/${names[$i]}.log" |
          sed "s/^/lfr: fuzz: ${names[$i]}: /" >&2 || true
      else
        failed=1
        say "fuzz: ${names[$i]} found something:"
        tail -n 60 "build/fuzz/${names[$i]}.log" >&2
      fi
    done
  done
  [ "$failed" -eq 0 ] || exit 1
  say "fuzz: ${#fuzzers[@]} targets ran ${seconds}s each without a finding"
}

# The sample models the demo and the soak run on (the shared data beside the checkout).
models_dir() {
  local dir="${LFR_MODELS:-../shared/data/models}"
  [ -d "$dir" ] || { say "no sample models at $dir (set LFR_MODELS to their folder)"; exit 1; }
  printf '%s\n' "$dir"
}

cmd_demo() {
  local report="${1:-demo-report}" models
  models=$(models_dir)
  cmd_build release
  say "demo: light fields and a database for three sample models (made once, then cached),"
  say "demo: then 10 s of the nominal scenario at 30 fps through the onboard pipeline"
  local rc=0
  build/release/tools/lfr hil --scenario scenarios/nominal.toml --models "$models" \
    --report "$report" || rc=$?
  # The demo shows the run; a threshold the run missed is reported above (exit 1 of lfr hil
  # with a report written), not a failure of the demo.
  [ -f "$report/summary.json" ] || { say "demo: the run did not finish (exit $rc)"; exit 1; }
  say "demo: report in $report/: frames.png, latency.png, timeline.png (README.md there says how to read them)"
}

cmd_bench() {
  local models
  models=$(models_dir)
  cmd_build release
  say "bench: the soak scenario, 100,000 frames in simulated time with faults throughout"
  build/release/tools/lfr hil --scenario scenarios/soak.toml --models "$models" --json \
    --report build/soak-report
}

main() {
  local cmd="${1:-}"
  [ $# -gt 0 ] && shift
  case "$cmd" in
    deps) [ $# -eq 0 ] || { say "deps takes no arguments"; exit 2; }; cmd_deps ;;
    build) [ $# -le 1 ] || { say "build takes at most a preset"; exit 2; }; cmd_build "$@" ;;
    test) [ $# -le 1 ] || { say "test takes at most a preset"; exit 2; }; cmd_test "$@" ;;
    lint) [ $# -eq 0 ] || { say "lint takes no arguments"; exit 2; }; cmd_lint ;;
    fuzz) [ $# -le 1 ] || { say "fuzz takes at most a number of seconds"; exit 2; }; cmd_fuzz "$@" ;;
    demo) [ $# -le 1 ] || { say "demo takes at most a report folder"; exit 2; }; cmd_demo "$@" ;;
    bench) [ $# -eq 0 ] || { say "bench takes no arguments"; exit 2; }; cmd_bench ;;
    ci) [ $# -eq 0 ] || { say "ci takes no arguments"; exit 2; }; exec bash .ci/run ;;
    -h | --help | help) usage ;;
    "") usage; exit 2 ;;
    *) say "unknown command '$cmd'"; usage; exit 2 ;;
  esac
}

main "$@"
