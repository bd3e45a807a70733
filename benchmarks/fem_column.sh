#!/bin/bash
# Benchmark of the two-phase column collapse: the paper's Fig. 4 case
# (parameter_files/column_collapse.prm) to t = 5 at the finest levels 5 and
# 6 (and 7 when level 6 on 2 ranks took under 30 s, so that level 7 fits in
# about 2 minutes), on 1 and 2 MPI ranks, side by side with a baseline
# built from a git worktree of a named commit, in the same run: each
# configuration runs the current build, then the baseline, one after the
# other, so the ratio is measured on the same machine under the same load.
#
#   benchmarks/fem_column.sh [--build DIR] [--base-commit COMMIT]
#                            [--base-tree DIR] [--levels "5 6"]
#                            [--ranks "1 2"] [--no-base] [--no-7]
#                            [--set SECTION/ENTRY=VALUE]... [--out DIR]
#
# --set overrides an entry in both builds' runs (it must exist in both
# schemas, e.g. "Time stepping/End time=0.5" for a quick check).
# The baseline worktree (default: a worktree of COMMIT in
# ../slump-base-COMMIT next to the repository) is created with
# `git worktree add` and built (Release) when it has no build/fem/slump-fem;
# it runs its own parameter_files/column_collapse.prm (the entries of its
# version). Printed per run: wall time, steps, linearisations per step,
# factorisations (the baseline factorises at every linear solve), the time
# per phase (TimerOutput: assembly, linear solve, level set, measurements,
# mesh = setup + adaptation), steps not converged, the front at t = 5, the
# area drift, and the load average (uptime) just before the run; then the
# ratios of the current build to the baseline. Writes into
# DIR/benchmark_column/ (DIR: the current build), or into --out DIR (e.g.
# a run with --no-base and --set entries of the current build only, kept
# beside the default one).
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build
base_commit=15211a0
base_tree=
levels="5 6"
ranks="1 2"
with_base=1
try7=1
sets=()
out=
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --base-commit) base_commit=$2; shift 2 ;;
    --base-tree) base_tree=$2; shift 2 ;;
    --levels) levels=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    --no-base) with_base=0; shift ;;
    --no-7) try7=0; shift ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "fem_column.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
build=$(cd "$build" && pwd)
py=/usr/bin/python3
[ -n "$out" ] || out=$build/benchmark_column
mkdir -p "$out"
out=$(cd "$out" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Not OMPI_MCA_mpi_yield_when_idle=1: with it every MPI progress call that
# finds nothing yields the core, and MUMPS polls MPI at every node of its
# triangular solves, even on one rank: the solves took 3.3x as long (2,587
# solves of the reference case in 8.95 s against 2.7 s, the run 17.5 s
# against 10.0 s, on the 2-core Zen 5 machine). Set it in the environment
# when the machine is oversubscribed and the ranks must not spin.

if [ $with_base = 1 ]; then
  [ -n "$base_tree" ] || base_tree=$(dirname "$here")/slump-base-$base_commit
  if [ ! -d "$base_tree" ]; then
    git -C "$here" worktree add --detach "$base_tree" "$base_commit"
  fi
  have=$(git -C "$base_tree" rev-parse HEAD)
  want=$(git -C "$here" rev-parse "$base_commit^{commit}")
  if [ "$have" != "$want" ]; then
    echo "fem_column.sh: $base_tree is at $have, not $base_commit ($want)" >&2
    exit 2
  fi
  if [ ! -x "$base_tree/build/fem/slump-fem" ]; then
    cmake -S "$base_tree" -B "$base_tree/build" -DCMAKE_BUILD_TYPE=Release
    cmake --build "$base_tree/build" -j2 --target slump-fem
  fi
fi
echo "current: $(git -C "$here" rev-parse --short HEAD)$(git -C "$here" diff --quiet HEAD -- fem common || echo ' (+ uncommitted changes)'), build $build"
[ $with_base = 1 ] && echo "baseline: $base_commit ($want), worktree $base_tree"

run() { # tree directory level np
  local tree=$1 dir=$2 level=$3 np=$4
  local npargs=()
  [ "$np" -gt 1 ] && npargs=(--np "$np")
  uptime | sed 's/.*load average: //' > "$dir.load"
  $py "$tree/tests/fem/column/column_test.py" run "$tree/build/fem/slump-fem" \
    "$tree/parameter_files/column_collapse.prm" "$dir" "${npargs[@]}" \
    --set "Mesh refinement/Maximum level=$level" \
    --set "Output/Write fields=false" --set "Output/Write PNG=false" \
    --set "Checkpoint/Interval=0" \
    --set "Checkpoint/Resume=false" "${sets[@]}" > "$dir.log" 2>&1 || {
    echo "run $dir failed (log $dir.log)" >&2
    tail -5 "$dir.log" >&2
    return 1
  }
}

table() { # the run directories
  $py - "$@" <<'PY'
import json, re, sys
head = ("%-9s %-3s %-3s %7s %5s %6s %6s %6s %6s %6s %6s %6s %5s %8s %9s  %s"
        % ("build", "L", "np", "wall s", "steps", "lin/st", "fact", "asm s",
           "solve", "lset", "meas", "mesh", "!conv", "front", "area dr", "load"))
print(head)
rows = {}
for d in sys.argv[1:]:
    s = json.load(open(d + "/summary.json"))
    phases = {}
    for line in open(d + ".log"):
        f = [x.strip() for x in line.split("|")]
        if len(f) >= 6 and re.match(r"^\d+$", f[2] or "x"):
            avg = float(f[4].rstrip("s"))
            phases[f[1]] = phases.get(f[1], 0.) + avg
    asm = sum(v for k, v in phases.items() if k.startswith("assembly"))
    mesh = phases.get("setup", 0.) + phases.get("adaptation", 0.)
    name, level, np = d.rsplit("/", 1)[1].split("_")
    fact = s.get("factorisations", s["linear_iterations"])
    print("%-9s %-3s %-3s %7.1f %5d %6.2f %6d %6.1f %6.1f %6.1f %6.1f %6.1f %5d %8.4f %9.2e  %s"
          % (name, level[1:], np[2:], s["wall_time_s"], s["n_steps"],
             s["nonlinear_iterations"] / s["n_steps"], fact, asm,
             phases.get("linear solve", 0.), phases.get("level set", 0.),
             phases.get("measurements", 0.), mesh, s["steps_not_converged"],
             s["runout_final"], s["area_drift"], open(d + ".load").read().strip()))
    rows[(name, level, np)] = s
print()
for (name, level, np), s in sorted(rows.items()):
    b = rows.get(("baseline", level, np))
    if name == "current" and b:
        print("L%s np %s: %.1fx faster than the baseline (%.1f s against %.1f s); "
              "front %+.2e, area drift %.2e against %.2e"
              % (level[1:], np[2:], b["wall_time_s"] / s["wall_time_s"],
                 s["wall_time_s"], b["wall_time_s"],
                 s["runout_final"] - b["runout_final"], s["area_drift"],
                 b["area_drift"]))
for (name, level, np), s in sorted(rows.items()):
    o = rows.get((name, level, "np1"))
    if np == "np2" and o:
        print("%s L%s: 2 ranks %.2fx the speed of 1 (front 1 vs 2 ranks %+.2e)"
              % (name, level[1:], o["wall_time_s"] / s["wall_time_s"],
                 s["runout_final"] - o["runout_final"]))
PY
}

dirs=()
for level in $levels; do
  for np in $ranks; do
    d=$out/current_L${level}_np$np
    run "$here" "$d" "$level" "$np" && dirs+=("$d")
    if [ $with_base = 1 ]; then
      d=$out/baseline_L${level}_np$np
      run "$base_tree" "$d" "$level" "$np" && dirs+=("$d")
    fi
  done
done
# Level 7 (the current build only) when level 6 on 2 ranks promises it
# under about 2 minutes (the cost grows about 4x a level).
l6=$out/current_L6_np2/summary.json
if [ $try7 = 1 ] && [ -f "$l6" ] && $py -c "import json,sys; sys.exit(0 if json.load(open('$l6'))['wall_time_s'] < 30 else 1)"; then
  d=$out/current_L7_np2
  run "$here" "$d" 7 2 && dirs+=("$d")
fi
table "${dirs[@]}"
