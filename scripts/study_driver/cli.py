"""The command line of slump_study.py: options, examples, and the mapping
of errors to exit codes (2 bad input, 4 interrupted; a traceback only for a
bug)."""
import argparse
import glob
import os
import signal
import sys

from .errors import StudyError, StudyInterrupted

REPO = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))


def find_study(name):
    """A study file of the repository by name, wherever parameter_files/
    keeps it (relative to the repository root, for the examples)."""
    found = sorted(glob.glob(os.path.join(REPO, "parameter_files", "**", name),
                             recursive=True))
    return os.path.relpath(found[0], REPO) if found else None


def examples():
    lines = ["examples (from the repository root, after "
             "bash scripts/setup.sh build):"]
    series_b = find_study("study_dem_series_B.prm")
    threshold = find_study("study_fem_threshold_height.prm")
    if series_b:
        lines += [f"  scripts/slump_study.py {series_b} --dry-run",
                  "      print the cases of Table II, series B, without "
                  "running them",
                  f"  scripts/slump_study.py {series_b}",
                  "      run them on a local cluster, one case per core",
                  f"  scripts/slump_study.py {series_b} --scheduler-file "
                  "~/scheduler.json",
                  "      run them on a Dask cluster (README: the cluster "
                  "recipe)"]
    if threshold:
        lines += [f"  scripts/slump_study.py {threshold} --jobs 2",
                  "      the Fig. 6 threshold by bisection, two cases a "
                  "round"]
    return "\n".join(lines)


def parser(doc):
    p = argparse.ArgumentParser(
        prog="slump_study.py", description=doc,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=examples())
    p.add_argument("study", help="the study file (.prm)")
    p.add_argument("--jobs", metavar="N",
                   help="cases at once (overrides Study/Jobs; 0: as many as "
                   "the workers' cores allow); also the points per round of "
                   "a bisection")
    p.add_argument("--build-dir", metavar="DIR",
                   default=os.path.join(REPO, "build"),
                   help="where slump's executables are (default: build/ of "
                   "the repository)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run the cases on the Dask scheduler at ADDRESS "
                       "(tcp://host:port) instead of a local cluster")
    where.add_argument("--scheduler-file", metavar="FILE",
                       help="the same, for the scheduler that wrote FILE "
                       "(dask-scheduler --scheduler-file FILE)")
    p.add_argument("--dry-run", action="store_true",
                   help="print every case's directory and case file, run "
                   "nothing")
    return p


def dry_run(study):
    """Print the cases a run would start with: the grid's, or, for a
    bisection, its first round (the later rounds depend on the verdicts)."""
    from . import bisection, cases
    from .runner import local_concurrency
    grid = cases.grid_cases(study)
    if study.mode == "bisection":
        k = local_concurrency(study)
        rounds = [bisection.Bisection(c, study.bisection, k) for c in grid]
        grid = [b.case(p) for b in rounds for p in b.points()]
    for c in grid:
        case = cases.Case(study, c)
        print(case.directory)
        print(case.text)
    return 0


def _terminate(signum, frame):
    raise KeyboardInterrupt


def main(argv, doc):
    args = parser(doc).parse_args(argv)
    try:
        from .runner import StudyRun
        from .study_file import StudyFile
        study = StudyFile(args.study, os.path.abspath(args.build_dir),
                          args.jobs)
        if args.dry_run:
            return dry_run(study)
        # A batch system stops a job with SIGTERM: stop as on Ctrl-C.
        signal.signal(signal.SIGTERM, _terminate)
        return StudyRun(study, args.scheduler, args.scheduler_file).run()
    except StudyError as e:
        print(f"slump-study: error: {e}", file=sys.stderr)
        return e.exit_code
    except StudyInterrupted as e:
        print(f"slump-study: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print("slump-study: interrupted", file=sys.stderr)
        return StudyInterrupted.exit_code
