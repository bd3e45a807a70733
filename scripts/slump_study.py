#!/usr/bin/python3
"""slump-study: parameter studies over slump-fem / slump-dem runs, on Dask.

A study is a .prm file (the solvers' syntax) naming a base parameter file,
the executable, and either a grid of values (Mode = grid) or a threshold to
find (Mode = bisection). Every case is a run of its own in
<Output directory>/cases/<name>/, with a case.prm that includes the base
file and sets the swept entries. The study writes one CSV row per run
(results.csv; thresholds.csv for a bisection), study.json, and the figures
named in `Figures` (see slump_figures.py).

Where the cases run: each case is one Dask task that runs the solver as a
subprocess in its case directory. By default the driver starts a Dask
LocalCluster of single-threaded workers, one per core (one per
`Cores per case` cores). With --scheduler ADDRESS or --scheduler-file FILE
it sends the cases to an existing Dask scheduler instead, whose workers
(on any machines that see the same files) declare their cores:
dask-worker --nthreads N --resources cores=N (README: the cluster recipe).

What is reused: a case whose directory holds a finished result of the same
fully expanded input (the base file, its includes and the case's entries)
run by the same executable (SHA-256 and --version) is not run again; any
other case is, and its directory is cleared first. So an interrupted or
edited study resumes and reruns exactly what it must. Before any case runs,
each is checked with the solver's `--validate` when it has one; one failure
refuses the study (exit 2, nothing run). Only one invocation of a study
runs at a time (study.lock).

Ctrl-C (or SIGTERM): queued cases are cancelled and never start, running
ones get SIGTERM, write their checkpoint and exit 4; results.csv is written
with what is done; the next invocation resumes. A failed case is reported
with its exit code and message and the others go on. A worker that dies has
its case re-run on another worker.

Exit codes: 0 every case ran (or was reused), 1 some case failed, 2 bad
input (the message names the file, the line and the entry), 4 interrupted.

Study file (the entries of parameter_files/dem_column.prm):

    subsection Study
      set Executable          = slump-dem      # or slump-fem, or a path
      set Base parameter file = dem_column.prm # relative to the study file
      set Output directory    = runs/my_study  # relative to the cwd
      set Output entry        = Output/Directory
      set Mode                = grid           # grid | bisection
      set Figures             = fig9, fig10    # see slump_figures.py
      set Jobs                = 0    # cases at once; 0: all the cores allow
      set Timeout             = 3600 # s per case; 0: none
      set MPI ranks           = 1    # > 1: run under `MPI launcher -np N`
      set MPI launcher        = mpirun
      set Cores per case      = 0    # cores a case needs; 0: MPI ranks
    end
    subsection Grid
      # one entry per swept parameter, named by its path in the base file;
      # the cases are the cartesian product of the lists. "@OTHER" makes a
      # parameter follow another (zipped), "@OTHER*2" scales it, and
      # "= EXPR" computes it from the others, named in braces (evaluated
      # per case, after a bisection has set its parameter). Names starting
      # with $ are study variables: swept and recorded, but not written
      # into the case file (use them in formulas):
      #   set $aspect = 1, 2
      #   set Column/Half width = = {Column/Height} / {$aspect}
      set Column/Height      = 10, 16, 22
      set Column/Half width  = @Column/Height
      set Column/Bond number = 0, 50, 100
    end
    subsection Fixed
      set Solver/Seed = 3           # applied to every case
    end
    subsection Bisection            # with Mode = bisection
      set Parameter          = Column/Height
      set Stable bound       = 5     # a value known to stand
      set Unstable bound     = 40    # a value known to collapse
      set Relative tolerance = 0.02
      # each grid case of subsection Grid gets its own bisection
    end
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

if __name__ == "__main__":
    from study_driver import cli
    sys.exit(cli.main(sys.argv[1:], __doc__))
