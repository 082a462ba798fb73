#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# into build-fuzz/, seeds their corpora from examples/ and tests/fixtures/, and runs each for
# SECONDS (default 60) on one core at the lowest CPU priority (FUZZ_NICE, default 19, sets another). Findings (crash-*, leak-*,
# timeout-*, oom-*) are written into build-fuzz/findings/<target>/; a non-zero exit means one was
# found. Usage: scripts/fuzz.sh [SECONDS] [TARGET]...   (docs/robustness.md)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_scenario fuzz_fem_input fuzz_campaign fuzz_checkpoint)
echo "${FUZZ_NICE:-19}" > /proc/$$/autogroup 2>/dev/null || true
scripts/install_deps.sh fuzz
build=build-fuzz
if [ ! -f $build/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B $build -DCMAKE_BUILD_TYPE=Release -DTABOR_BUILD_FUZZERS=ON -DTABOR_WITH_FEM=OFF \
    -DTABOR_WITH_SUNDIALS=OFF -DTABOR_BUILD_TESTS=OFF -DTABOR_BUILD_BENCH=OFF
fi
cmake --build $build -j "${JOBS:-2}" --target "${targets[@]}"

# seed corpora: the shipped inputs, each also with a few --set overrides after a NUL byte
seed() {  # seed DIR FILES...
  local dir=$1; shift
  mkdir -p "$dir"
  for f in "$@"; do
    cp "$f" "$dir/$(basename "$(dirname "$f")")_$(basename "$f")"
    { cat "$f"; printf '\0stages.0.max_duration_s=9007199254740993\nrun.name=x\n'; } > "$dir/$(basename "$f").set"
  done
}
corpus=$build/corpus
seed $corpus/fuzz_scenario examples/demo/*.toml examples/heap/*.toml examples/uniaxial/*.toml examples/spreading/*.toml tests/fixtures/*.toml
seed $corpus/fuzz_fem_input examples/fem/*.toml tests/fixtures/fem_lennard_jones.toml
seed $corpus/fuzz_campaign examples/calibration/*.toml
mkdir -p $corpus/fuzz_checkpoint
export TABOR_FUZZ_CHECKPOINT_SEED=$corpus/fuzz_checkpoint/config_base_step30
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:abort_on_error=1

status=0
for t in "${targets[@]}"; do
  mkdir -p $build/findings/$t
  echo "fuzz.sh: $t for $seconds s" >&2
  if ! $build/fuzz/$t $corpus/$t -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -max_len=65536 \
       -artifact_prefix=$build/findings/$t/ -print_final_stats=1 2> $build/findings/$t.log; then
    status=1
    echo "fuzz.sh: $t found something: $build/findings/$t/ ($build/findings/$t.log)" >&2
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" $build/findings/$t.log | sed "s/^/$t: /" >&2 || true
done
exit $status
