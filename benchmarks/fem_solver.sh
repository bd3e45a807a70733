#!/bin/bash
# Benchmark of the continuum solver core (not part of ctest): the
# variable-viscosity Stokes/Oseen problem of benchmarks/fem_stokes_contrast.prm
# (5 BDF steps, viscosity contrast 1e5, Newton) at 17.9k DoFs (the size of
# the reference codes' yardstick) and 98k DoFs, with the direct (MUMPS) and the
# iterative (FGMRES + AMG / Cahouet-Chabard) solver, serial and on 2 MPI
# ranks. Per run it prints DoFs, nonlinear and linear iterations, assembly
# and solve time per step, and the linear solves split into
#   cold: the first nonlinear iteration of a step (from the extrapolated
#         state; the AMG is built there unless 'Preconditioner rebuild'
#         keeps the previous one; "built" counts the solves that built it),
#   warm: the later iterations of the same step (the update from the
#         current iterate, tolerance tied to the nonlinear residual, the
#         preconditioner reused when allowed),
# with the mean iterations and seconds (set-up + iterations) per solve, and
# the mean set-up time of the solves that built the AMG (for the direct
# solver: the factorisation). FGMRES rows:
#   fgmres           the defaults (adaptive AMG reuse, Eisenstat-Walker);
#   fgmres-fixed     relative tolerance 1e-6 for every solve, AMG rebuilt
#                    at each step's first iteration: the yardstick's setting
#                    (cold = built AMG + 1e-6 reduction; warm = from the
#                    previous iterate to the nonlinear tolerance);
#   fgmres-previous  the settings before the solver rework of 13 Dec 2026 (AMG rebuilt per
#                    solve, 1e-6 for every solve, no open-boundary term in
#                    the Schur-complement Laplacian), for comparison under
#                    the same machine load. Not bitwise the old code: its
#                    Laplacian was weighted by dt/rho instead of 1/rho with
#                    a0 applied afterwards; being pure Neumann (singular),
#                    its AMG is round-off sensitive and the old code took
#                    ~50 iterations per solve where this row takes ~70.
# The 17.9k runs are repeated (REPEAT, default 3) and every figure is the
# minimum over the repetitions (the machine is shared: the minimum is the
# least disturbed figure; iteration counts are deterministic).
# With BAGNOLD=1 the steady mu(I) Bagnold layer (84k DoFs, Newton) is run
# too (the FGMRES runs take several minutes each).
#
# usage: benchmarks/fem_solver.sh [BUILD_DIR]   (default: build-release,
#        configured as Release and built if slump-fem is missing)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build-release}
REPEAT=${REPEAT:-3}
if [ ! -x "$BUILD/fem/slump-fem" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DSLUMP_BUILD_DEM=OFF \
    -DSLUMP_BUILD_TESTS=OFF > /dev/null
  cmake --build "$BUILD" --target slump-fem -j2
fi
EXE=$BUILD/fem/slump-fem
WORK=$(mktemp -d /tmp/slump-fem-bench.XXXXXX)
echo "start $(date -u "+%H:%M UTC %d %b %Y"), load average: $(cut -d" " -f1-3 /proc/loadavg)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN=$(command -v mpirun || command -v mpiexec)

# make_prm NAME BASE REPS REFS SOLVER [extra .prm lines]
make_prm() {
  local name=$1 base=$2 reps=$3 refs=$4 solver=$5 extra=${6:-}
  local type=$solver linear=""
  case $solver in
    fgmres-fixed)
      type=fgmres
      linear='  set Forcing term = fixed
  set Preconditioner rebuild = every step' ;;
    fgmres-previous)
      type=fgmres
      linear='  set Forcing term = fixed
  set Nonlinear tolerance fraction = 0
  set Preconditioner rebuild = every iteration
  set Pressure Laplacian open-boundary penalty = 0' ;;
  esac
  cat > "$WORK/$name.prm" <<PRM
include $base
subsection Geometry
  set Repetitions = $reps
  set Global refinements = $refs
end
subsection Linear solver
  set Type = $type
  set Relative tolerance = 1e-6
$linear
end
subsection Nonlinear solver
  set Verbose = false
end
subsection Output
  set Directory = $WORK/$name
  set Write fields = false
  set Profile start =
  set Profile end =
end
$extra
PRM
}

BAGNOLD_EXTRA='subsection Geometry
  set Upper corner = 1, 1
end
subsection Nonlinear solver
  set Relative tolerance = 1e-8
end'

run() { # run NAME NP
  local name=$1 np=$2
  if [ "$np" = 1 ]; then
    "$EXE" "$WORK/$name.prm" > "$WORK/$name.log" 2>&1 || echo "$name: FAILED (see $WORK/$name.log)"
  else
    "$MPIRUN" -np "$np" "$EXE" "$WORK/$name.prm" > "$WORK/$name.log" 2>&1 || echo "$name: FAILED (see $WORK/$name.log)"
  fi
}

RUNS=()
STOKES=$ROOT/benchmarks/fem_stokes_contrast.prm
for np in 1 2; do
  for solver in direct fgmres fgmres-fixed fgmres-previous; do
    [ "$np" = 2 ] && [ "$solver" != direct ] && [ "$solver" != fgmres ] && continue
    for r in $(seq "$REPEAT"); do
      make_prm stokes17k_${solver}_np${np}_r$r "$STOKES" "11, 11" 2 $solver
      run stokes17k_${solver}_np${np}_r$r $np
    done
    RUNS+=("stokes17k_${solver}_np${np}")
  done
done
for np in 1 2; do
  for solver in direct fgmres fgmres-fixed; do
    [ "$np" = 2 ] && [ "$solver" = fgmres-fixed ] && continue
    make_prm stokes98k_${solver}_np${np}_r1 "$STOKES" "13, 13" 3 $solver
    run stokes98k_${solver}_np${np}_r1 $np
    RUNS+=("stokes98k_${solver}_np${np}")
  done
done
if [ "${BAGNOLD:-0}" = 1 ]; then
  for np in 1 2; do
    for solver in direct fgmres; do
      make_prm bagnold84k_${solver}_np${np}_r1 "$ROOT/parameter_files/fem_bagnold_22.prm" \
        "3, 3" 5 $solver "$BAGNOLD_EXTRA"
      run bagnold84k_${solver}_np${np}_r1 $np
      RUNS+=("bagnold84k_${solver}_np${np}")
    done
  done
fi

/usr/bin/python3 - "$WORK" "${RUNS[@]}" <<'PY'
import csv, glob, json, os, sys
work, runs = sys.argv[1], sys.argv[2:]

def figures(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    # Row 0 of a transient run is its initial state (no solve).
    ts = [t for t in csv.DictReader(open(os.path.join(d, "time_series.csv")))
          if float(t["step"]) > 0]
    it = [r for r in csv.DictReader(open(os.path.join(d, "nonlinear.csv")))
          if float(r["linear_iterations"]) > 0]
    n = len(ts)
    f = {"ranks": s["mpi_ranks"], "dofs": s["n_dofs"], "steps": n,
         "nl": sum(float(t["nonlinear_iterations"]) for t in ts) / n,
         "lin": sum(float(t["linear_iterations"]) for t in ts) / n,
         "asm": sum(float(t["assembly_s"]) for t in ts) / n,
         "sol": sum(float(t["solve_s"]) for t in ts) / n,
         "wall": s["wall_time_s"]}
    for key, rows in (("cold", [r for r in it if r["iteration"] == "0"]),
                      ("warm", [r for r in it if r["iteration"] != "0"])):
        m = max(len(rows), 1)
        f[key + "_n"] = len(rows)
        f[key + "_its"] = sum(float(r["linear_iterations"]) for r in rows) / m
        f[key + "_s"] = sum(float(r["linear_setup_s"]) + float(r["linear_solve_s"])
                            for r in rows) / m
        f[key + "_built"] = sum(float(r["preconditioner_rebuilt"]) for r in rows)
    b = [float(r["linear_setup_s"]) for r in it if r["preconditioner_rebuilt"] == "1"]
    f["build_s"] = sum(b) / max(len(b), 1)
    return f

print(f"{'run':30s} {'np':>2s} {'dofs':>6s} {'nl/st':>5s} {'lin/st':>6s} "
      f"{'asm/st s':>8s} {'sol/st s':>8s} | {'cold n':>6s} {'its':>5s} {'s':>6s} "
      f"{'built':>5s} | {'warm n':>6s} {'its':>5s} {'s':>6s} | {'build s':>7s} {'wall s':>6s}")
for r in runs:
    reps = sorted(glob.glob(os.path.join(work, r + "_r*")))
    fs = []
    for d in reps:
        try:
            fs.append(figures(d))
        except (OSError, KeyError, ValueError):
            pass
    if not fs:
        print(f"{r:30s} (failed)")
        continue
    f = {k: (min(x[k] for x in fs) if isinstance(fs[0][k], float) else fs[0][k])
         for k in fs[0]}
    print(f"{r:30s} {f['ranks']:2d} {f['dofs']:6d} {f['nl']:5.1f} {f['lin']:6.1f} "
          f"{f['asm']:8.3f} {f['sol']:8.3f} | {f['cold_n']:6d} {f['cold_its']:5.1f} "
          f"{f['cold_s']:6.3f} {f['cold_built']:5.0f} | {f['warm_n']:6d} "
          f"{f['warm_its']:5.1f} {f['warm_s']:6.3f} | {f['build_s']:7.3f} {f['wall']:6.1f}"
          + (f"  (min of {len(fs)})" if len(fs) > 1 else ""))
print("nl/st, lin/st: nonlinear and linear iterations per step (lin = 1 per")
print("direct solve); asm/st includes the line-search residuals; cold/warm s:")
print("mean set-up + iteration seconds per solve; build s: mean set-up of the")
print("solves that built the AMG (direct: the factorisation).")
PY
echo "(run directories in $WORK; load average: $(cut -d' ' -f1-3 /proc/loadavg))"
