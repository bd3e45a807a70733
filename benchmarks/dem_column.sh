#!/bin/bash
# Benchmark of the discrete column (issue 5): the largest series-B column
# (H0 = R0 = 46 d, about 4,200 grains) at Bond 125, from the release to rest
# (or the 1 s maximum slump time), on one core.
#
#   benchmarks/dem_column.sh [BUILD_DIR] [--sweep] [--seeds 1,2,3]
#
# The prepared column (rain + trim + settling, about 0.5 s simulated) is
# written to BUILD_DIR/benchmark_dem_column/prep/ on the first run and
# reused afterwards, so the figures printed are the slump's: wall time of
# the run (cohesion steps + slump), the slump's steps, mean NSGS sweeps per
# step, steps stopped at the sweep cap, contact updates per second, and
# the verdict. The column at Bond 125 is within a few per cent of its
# threshold here, so whether and how much it slumps, and with it the cost,
# changes with the realisation: --seeds runs one column per seed (each
# with its own preparation, one after the other) and prints each and the
# median. With --sweep it then runs the three Table II studies
# (parameter_files/studies/study_dem_series_{A,B,C}.prm, one case per core) and
# prints the wall time of the whole sweep.
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build-dem}" && pwd) # absolute: the .prm below names files in it
exe=$build/dem/slump-dem
out=$build/benchmark_dem_column
py=/usr/bin/python3
shift || true
sweep=no
seeds=1
while [ $# -gt 0 ]; do
  case "$1" in
    --sweep) sweep=yes ;;
    --seeds) seeds=$(echo "$2" | tr ',' ' '); shift ;;
    *) echo "dem_column.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out/prep"
summaries=()
for seed in $seeds; do
name=column46
[ "$seed" = 1 ] || name=column46_seed$seed
cat > "$out/$name.prm" <<PRM
include $here/parameter_files/dem_column.prm
subsection Column
  set Height             = 46
  set Half width         = 46
  set Bond number        = 125
  set Maximum slump time = 1
  set Preparation file   = $out/prep/
end
subsection Solver
  set Seed = $seed
end
subsection Output
  set Directory    = $out/$name
  set VTU interval = 0
end
PRM
if ! ls "$out"/prep/*seed${seed}_*.prep > /dev/null 2>&1; then
  echo "preparing the 46 d column of seed $seed (once) ..."
fi
start=$(date +%s.%N)
"$exe" "$out/$name.prm" > "$out/$name.log"
end=$(date +%s.%N)
summaries+=("$out/$name/summary.json")
$py - "$out/$name/summary.json" "$start" "$end" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
print(f"46 d column, seed {sys.argv[4]}, Bond {s['bond']:g}, {s['n_grains']} grains: "
      f"{'stable' if s['stable'] else 'slumped'} (dX = {s['dX']:.3f}, "
      f"dY = {s['dY']:.3f}, came to rest: {s['came_to_rest']})")
print(f"  process wall time {wall:.1f} s (run's own: {s['wall_time_s']:.1f} s)")
print(f"  slump: {s['slump_steps']} steps, {s['slump_mean_sweeps']:.1f} "
      f"sweeps/step, {s['slump_unconverged_steps']} steps at the sweep cap, "
      f"{s['slump_compute_time_s']:.1f} s of detection+solve+update, "
      f"{s['slump_contact_updates_per_s']:.3g} contact updates/s")
sweeps = s['slump_steps'] * s['slump_mean_sweeps']
if sweeps > 0:
    print(f"  {1e6 * s['slump_compute_time_s'] / sweeps:.1f} us per sweep "
          f"({sweeps / 1e6:.2f} million sweeps): the column at Bond 125 is "
          f"near its threshold, so the number of sweeps, unlike the time "
          f"per sweep, changes from one build or machine to the next "
          f"(doc/dem.md)")
print(f"  target: release to rest under 60 s on one core")
PY
done
if [ ${#summaries[@]} -gt 1 ]; then
  $py - "${summaries[@]}" <<'PY'
import json, statistics, sys
t = [json.load(open(f))['slump_compute_time_s'] for f in sys.argv[1:]]
print(f"{len(t)} seeds: slump compute {', '.join(f'{x:.1f}' for x in t)} s; "
      f"median {statistics.median(t):.1f} s, largest {max(t):.1f} s "
      f"(target 60 s)")
PY
fi
if [ "$sweep" = yes ]; then
  t0=$(date +%s)
  for s in A B C; do
    $py "$here/scripts/slump_study.py" \
      "$here/parameter_files/studies/study_dem_series_$s.prm" --build-dir "$build"
  done
  echo "Table II sweep (A, B, C): $(( $(date +%s) - t0 )) s wall (target 3600 s)"
fi
