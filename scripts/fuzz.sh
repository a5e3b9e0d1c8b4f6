#!/usr/bin/env bash
# The libFuzzer harnesses of fuzz/ (docs/fuzzing.md), run from the repository root:
#   bash scripts/fuzz.sh build           configure build-fuzz/ with clang (-DDVR_FUZZ=ON), build the
#                                        harnesses, make the seed corpora and dictionaries
#   bash scripts/fuzz.sh seeds           only (re)make the seeds: build-fuzz/fuzz/seeds/<harness>/
#   bash scripts/fuzz.sh smoke [NAME..]  each harness SMOKE_SECONDS (default 5) on its corpus; exits
#                                        non-zero when any harness reports a finding
#   bash scripts/fuzz.sh long [NAME..]   each harness RUNS executions (default 1000000), one after
#                                        the other; appends "harness runs seconds exec/s status" to
#                                        build-fuzz/fuzz/long.tsv
#   bash scripts/fuzz.sh run NAME [ARGS] one harness on its corpus with libFuzzer ARGS
# NAME is a harness without its fuzz_ prefix (pddl_domain, world, ...); none = all of them.
# Findings (crash-*, leak-*, timeout-*, oom-* inputs) are saved in build-fuzz/fuzz/findings/NAME/;
# new coverage inputs in build-fuzz/fuzz/corpus/NAME/ (kept between runs).
# Environment: FUZZ_BUILD_DIR (default build-fuzz), JOBS (default: number of cores), CI (warnings
# are errors when set), SMOKE_SECONDS, RUNS, FUZZ_TIMEOUT (seconds per input, default 10).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-}"
[ $# -gt 0 ] && shift
build_dir="${FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${JOBS:-$(nproc)}"
out="$build_dir/fuzz"

build() {
  local werror=OFF
  [ -n "${CI:-}" ] && werror=ON
  # -O1 and line tables only: findings get file:line stacks, the build stays short.
  CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DDVR_FUZZ=ON -DDVR_WERROR="$werror" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" >/dev/null
  cmake --build "$build_dir" -j "$jobs"
}

harnesses() {
  if [ $# -gt 0 ]; then
    printf '%s\n' "$@"
  else
    cat "$out/harnesses.txt"
  fi
}

# copy HARNESS FILES...: shipped files as seeds (named after their path, so that equal base names
# of different folders do not collide).
copy() {
  local harness="$1"
  shift
  mkdir -p "$out/seeds/$harness"
  local f
  for f in "$@"; do
    cp "$f" "$out/seeds/$harness/$(echo "$f" | tr '/' '_')"
  done
}

# seed HARNESS NAME TEXT: a seed written from TEXT (for short command-line style inputs).
seed() {
  mkdir -p "$out/seeds/$1"
  printf '%b' "$3" > "$out/seeds/$1/$2"
}

# yaml_dict HARNESS FILES...: the keys of the files plus YAML punctuation, as the harness's
# libFuzzer dictionary.
yaml_dict() {
  local harness="$1"
  shift
  {
    printf '"%s"\n' ': ' '- ' '{' '}' '[' ']' ', ' '&a ' '*a' '!!str ' '!!int ' '|' '>' '---' '...' '~' 'null' \
      'true' 'false' '.inf' '-.inf' '.nan' '0x' '1e308' '-1' '\"' "'" '#'
    grep -ohE '[A-Za-z_][A-Za-z0-9_]*:' "$@" | sort -u | sed 's/.*/"&"/'
  } > "$out/dict/$harness.dict"
}

seeds() {
  rm -rf "$out/seeds" "$out/dict"
  mkdir -p "$out/seeds" "$out/dict"
  local pddl=(domains/*/domain.pddl)
  copy sexpr "${pddl[@]}"
  copy pddl_domain "${pddl[@]}"
  copy world domains/assets/*_world.yaml
  copy urdf $(git ls-files '*.urdf')
  copy motion_scene domains/pick_place/motion_scenes/*.yaml
  copy planning_scene domains/*/scenes/*.yaml
  copy planner_config domains/*/planner.yaml
  copy bound_options motion/configs/*.yaml
  copy learning_config learning/configs/*.yaml
  copy problem_file data/nlp/*.json
  # Joint vectors as given to --q, and solver plans in the forms of solvers/attempts.h.
  seed joint_values home "0,-0.5,0,-2,0,2,-0.5,0.04"
  seed joint_values short "1e-3, -2.5"
  seed solver_plan id "nlopt/slsqp"
  seed solver_plan list "[ipopt, nlopt/slsqp]"
  seed solver_plan map "{solver: ipopt, options: {mu_strategy: adaptive}, max_iterations: 200, tolerance: 1e-6, time_limit_seconds: 5}"
  # The expressions of the shipped problem files, each behind the variable-count byte (10).
  local i=0 e
  while IFS= read -r e; do
    seed expression "expr_$i" "\\x0a$e"
    i=$((i + 1))
  done < <(grep -ohE '"(expr|objective)": *"[^"]*"' data/nlp/*.json | sed -E 's/^"[a-z]+": *"(.*)"$/\1/' | sort -u)
  # PDDL problems, datasets and model files from dvr's own writers.
  "$out/dvr_fuzz_make_seeds" "$out/seeds"
  cp "$out"/seeds/pddl_problem/* "$out/seeds/sexpr/"

  # Dictionaries: PDDL and the problem-file grammar are in fuzz/dict/; YAML and URDF ones are made
  # from the keys and tags of the seeds.
  cp fuzz/dict/pddl.dict "$out/dict/sexpr.dict"
  cp fuzz/dict/pddl.dict "$out/dict/pddl_domain.dict"
  cp fuzz/dict/pddl.dict "$out/dict/pddl_problem.dict"
  cp fuzz/dict/problem_file.dict "$out/dict/problem_file.dict"
  cp fuzz/dict/problem_file.dict "$out/dict/expression.dict"
  local h
  for h in world motion_scene planning_scene planner_config bound_options learning_config solver_plan; do
    yaml_dict "$h" "$out/seeds/$h"/* motion/configs/bounds.yaml
  done
  {
    grep -ohE '<[a-z_]+|</[a-z_]+>|[a-z_]+="' "$out"/seeds/urdf/* | sort -u | sed 's/"/\\"/g; s/.*/"&"/'
    printf '"%s"\n' '/>' '>' '<!--' '-->' '<?xml version=\"1.0\"?>'
  } > "$out/dict/urdf.dict"
  echo "fuzz: seeds of $(harnesses | wc -l) harnesses in $out/seeds"
}

# fuzz HARNESS ARGS...: runs the harness on its corpus (new inputs into corpus/, seeds read only).
fuzz() {
  local h="$1"
  shift
  local bin="$out/fuzz_$h"
  [ -x "$bin" ] || { echo "fuzz: no harness $bin (bash scripts/fuzz.sh build)" >&2; return 2; }
  mkdir -p "$out/corpus/$h" "$out/findings/$h"
  local dict=()
  [ -f "$out/dict/$h.dict" ] && dict=(-dict="$out/dict/$h.dict")
  LSAN_OPTIONS="suppressions=$(pwd)/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" \
  "$bin" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -artifact_prefix="$out/findings/$h/" \
    -print_final_stats=1 "${dict[@]}" "$@" "$out/corpus/$h" "$out/seeds/$h"
}

# exec_count LOG: the executions libFuzzer reports in its final stats.
exec_count() {
  sed -n 's/^stat::number_of_executed_units: *//p' "$1" | tail -1
}

smoke() {
  local failed=() h log
  log="$(mktemp)"
  for h in $(harnesses "$@"); do
    if fuzz "$h" -max_total_time="${SMOKE_SECONDS:-5}" >"$log" 2>&1; then
      echo "fuzz smoke: $h ok, $(exec_count "$log") executions"
    else
      echo "fuzz smoke: $h FAILED (finding in $out/findings/$h/):"
      tail -n 40 "$log"
      failed+=("$h")
    fi
  done
  rm -f "$log"
  if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz smoke: findings in ${failed[*]}" >&2
    return 1
  fi
  echo "fuzz smoke: no findings in $(harnesses "$@" | wc -l) harnesses"
}

long() {
  local runs="${RUNS:-1000000}" failed=() h log start seconds count status
  for h in $(harnesses "$@"); do
    log="$out/long_$h.log"
    start=$(date +%s)
    status=ok
    fuzz "$h" -runs="$runs" >"$log" 2>&1 || status=FAILED
    seconds=$(($(date +%s) - start))
    count="$(exec_count "$log")"
    printf '%s\t%s\t%s\t%s\t%s\n' "$h" "${count:-0}" "$seconds" "$(( ${count:-0} / (seconds > 0 ? seconds : 1) ))" "$status" \
      | tee -a "$out/long.tsv"
    [ "$status" = ok ] || failed+=("$h")
  done
  if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz long: findings in ${failed[*]} (logs: $out/long_NAME.log)" >&2
    return 1
  fi
}

case "$mode" in
  build)
    build
    seeds
    ;;
  seeds) seeds ;;
  smoke) smoke "$@" ;;
  long) long "$@" ;;
  run)
    [ $# -ge 1 ] || { echo "usage: bash scripts/fuzz.sh run NAME [libFuzzer args]" >&2; exit 2; }
    fuzz "$@"
    ;;
  *)
    echo "usage: bash scripts/fuzz.sh build|seeds|smoke|long|run [NAME...]" >&2
    exit 2
    ;;
esac
