#!/bin/bash
# Benchmark of the discrete column: the largest series-B column (H0 = R0 =
# 46 d, about 4,200 grains) at Bond 125, from the release to rest (or the
# 1 s maximum slump time), for every NSGS kernel this build and processor
# have (scalar, AVX2, AVX-512) on 1 and 2 threads.
#
#   benchmarks/dem_column.sh [BUILD_DIR] [--seeds 1,2,3] [--kernels LIST]
#                            [--threads 1,2] [--sweep]
#
# The prepared column (rain + trim + settling, about 0.5 s simulated) of a
# seed is written to BUILD_DIR/benchmark_dem_column/prep/ by its first run
# and reused by the others and by later invocations (the kernel and the
# threads are not part of its key: they do not change the result). For
# each seed, kernel and thread count the script prints the slump's figures
# (steps, mean NSGS sweeps per step, steps at the sweep cap, compute time of
# detection + solve + update from the release to rest, contact updates per
# second, the verdict), then a table with the median over the seeds and the
# speed-up over the scalar kernel on one thread, and whether every variant
# of a seed gave the same column (the kernels and thread counts give the
# same bits, so they must). The column at Bond 125 is within a few per cent
# of its threshold, so whether and how much it slumps, and with it the
# cost, changes with the seed. --kernels (default: avx512,avx2,scalar, the
# ones not available here skipped) and --threads (default 1,2) restrict
# the variants. With --sweep it then runs the three Table II studies
# (parameter_files/studies/study_dem_series_{A,B,C}.prm, one case per core) and
# prints the wall time of the whole sweep.
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd) # absolute: the .prm below names files in it
exe=$build/dem/slump-dem
out=$build/benchmark_dem_column
py=/usr/bin/python3
shift || true
sweep=no
seeds=1
kernels="avx512 avx2 scalar"
threads="1 2"
while [ $# -gt 0 ]; do
  case "$1" in
    --sweep) sweep=yes ;;
    --seeds) seeds=$(echo "$2" | tr ',' ' '); shift ;;
    --kernels) kernels=$(echo "$2" | tr ',' ' '); shift ;;
    --threads) threads=$(echo "$2" | tr ',' ' '); shift ;;
    *) echo "dem_column.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out/prep"
echo "processor: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(cut -d' ' -f1-3 /proc/loadavg | sed 's/^/load average /')"
summaries=()
for seed in $seeds; do
  for kernel in $kernels; do
    for t in $threads; do
      name=column46_seed${seed}_${kernel}_${t}t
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
  set Seed    = $seed
  set Kernel  = $kernel
  set Threads = $t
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
      if ! "$exe" "$out/$name.prm" > "$out/$name.log" 2>&1; then
        if grep -q "Solver/Kernel = $kernel" "$out/$name.log"; then
          echo "seed $seed, $kernel kernel: $(grep -o 'Solver/Kernel.*' "$out/$name.log" | head -1)"
          continue 2 # not available here: skip the kernel
        fi
        cat "$out/$name.log" >&2
        exit 1
      fi
      end=$(date +%s.%N)
      summaries+=("$out/$name/summary.json")
      $py - "$out/$name/summary.json" "$start" "$end" "$seed" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
sweeps = s['slump_steps'] * s['slump_mean_sweeps']
per = f", {1e6 * s['slump_compute_time_s'] / sweeps:.1f} us per sweep" if sweeps else ""
print(f"seed {sys.argv[4]}, {s['nsgs_kernel']} kernel, {s['nsgs_threads']} "
      f"thread(s): {s['n_grains']} grains, "
      f"{'stable' if s['stable'] else 'slumped'} (dX = {s['dX']:.3f}, "
      f"dY = {s['dY']:.3f}, at rest: {s['came_to_rest']}); slump "
      f"{s['slump_steps']} steps, {s['slump_mean_sweeps']:.1f} sweeps/step, "
      f"{s['slump_unconverged_steps']} at the cap: "
      f"{s['slump_compute_time_s']:.1f} s of compute{per}, "
      f"{s['slump_contact_updates_per_s']:.3g} contact updates/s "
      f"(process {wall:.1f} s; load average {sys.argv[5]})", flush=True)
PY
    done
  done
done
[ ${#summaries[@]} -gt 0 ] || exit 0
$py - "${summaries[@]}" <<'PY'
import json, statistics, sys
from collections import defaultdict
runs = [json.load(open(f)) for f in sys.argv[1:]]
time = defaultdict(dict)   # (kernel, threads) -> seed -> compute time
column = defaultdict(set)  # seed -> the columns the variants gave
for f, s in zip(sys.argv[1:], runs):
    seed = f.split('_seed')[1].split('_')[0]
    key = (s['nsgs_kernel'], s['nsgs_threads'])
    time[key][seed] = s['slump_compute_time_s']
    column[seed].add((s['n_grains'], s['dX'], s['dY'], s['slump_steps'],
                      s['slump_mean_sweeps'], s['Z'], s['Zc']))
order = {'scalar': 0, 'avx2': 1, 'avx512': 2}
base = time.get(('scalar', 1))
print("\nslump compute time from the release to rest, s (target: median "
      "<= 30 s on 2 cores):")
for key in sorted(time, key=lambda k: (order[k[0]], k[1])):
    t = time[key]
    med = statistics.median(t.values())
    line = (f"  {key[0]:>6} kernel, {key[1]} thread(s): "
            + ", ".join(f"seed {k} {v:.1f}" for k, v in sorted(t.items()))
            + f"; median {med:.1f}, largest {max(t.values()):.1f}")
    if base and key != ('scalar', 1):
        common = [k for k in t if k in base]
        if common:
            speedup = statistics.median(base[k] / t[k] for k in common)
            line += f" ({speedup:.2f}x the scalar kernel on 1 thread)"
    one = time.get((key[0], 1))
    if key[1] == 2 and one:
        common = [k for k in t if k in one]
        if common:
            line += (f", {statistics.median(one[k] / t[k] for k in common):.2f}x"
                     f" its 1 thread")
    print(line)
for seed, c in sorted(column.items()):
    print(f"  seed {seed}: " + ("every variant gave the same column (grains, "
          "dX, dY, steps, sweeps, Z, Zc)" if len(c) == 1 else
          f"the variants gave {len(c)} different columns: {sorted(c)}"))
PY
if [ "$sweep" = yes ]; then
  t0=$(date +%s)
  for s in A B C; do
    $py "$here/scripts/slump_study.py" \
      "$here/parameter_files/studies/study_dem_series_$s.prm" --build-dir "$build"
  done
  echo "Table II sweep (A, B, C): $(( $(date +%s) - t0 )) s wall (target 600 s)"
fi
