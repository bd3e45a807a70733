#!/usr/bin/env python3
"""What a run leaves in its output directory and what it refuses to touch
(the modes below; each exits 1 with FAIL lines on a failed check):

  validate EXE GOOD.prm GOOD_DIR BAD.prm BAD_DIR
      --validate on a good file exits 0, prints the estimate and "valid";
      on a bad one exits 2 naming the entry; neither creates its output
      directory.
  stale_summary EXE GOOD.prm OTHER.prm OTHER_OVERWRITE.prm DIR
      GOOD.prm runs into DIR; OTHER.prm (another input that fails) into the
      same DIR is refused (exit 2) leaving DIR's summary.json unchanged;
      with Output/Overwrite = true it runs and fails (exit 3) and no
      summary.json stands beside its output (the earlier one is
      summary.previous.json).
  provenance EXE DIR
      DIR (a finished run's) holds original.prm, which --validate accepts
      as the input of DIR's results, and summary.json names the version of
      EXE --version, the build type, the MPI ranks and the threads.
  semicolon EXE BASE.prm ROOT
      a run of BASE.prm whose output directory is "ROOT/out;touch
      ROOT/INJECTED" (its plot script run on it) exits 0, that directory
      exists and ROOT/INJECTED (what a shell would make of the name) does
      not.
  mpi_one_message MPIEXEC EXE BAD.prm
      mpirun -np 2 on a bad file: exit 2 and one error line, not one per
      rank.
  mpi_interrupt MPIEXEC EXE PRM DIR
      mpirun -np 2 of a column interrupted once the run has written a few
      time steps, by SIGTERM to the ranks (what a batch system sends every
      task) and by SIGUSR1 to mpirun (which forwards it; SIGTERM to mpirun
      itself makes Open MPI kill the ranks and exit 1): exit 4 both times,
      a checkpoint written, as without MPI.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

FAILED = []


def check(condition, message):
    if not condition:
        print("FAIL: " + message)
        FAILED.append(message)


def run(command, **kwargs):
    r = subprocess.run(command, capture_output=True, text=True, timeout=600,
                       **kwargs)
    print("$ " + " ".join(command) + f"  -> exit {r.returncode}")
    print(r.stdout[-1500:])
    print(r.stderr[-1500:], file=sys.stderr)
    return r


def read_json(path):
    with open(path) as f:
        return json.load(f)


def validate(exe, good, good_dir, bad, bad_dir):
    for d in (good_dir, bad_dir):
        shutil.rmtree(d, ignore_errors=True)
    r = run([exe, "--validate", good])
    check(r.returncode == 0, f"--validate {good}: exit {r.returncode}")
    check("valid" in r.stdout and "memory" in r.stdout,
          "--validate printed no estimate and verdict")
    check(not os.path.exists(good_dir), f"--validate created {good_dir}")
    r = run([exe, "--validate", bad])
    check(r.returncode == 2, f"--validate {bad}: exit {r.returncode}")
    check(os.path.basename(bad) in r.stderr,
          "the message does not name the file")
    check(not os.path.exists(bad_dir), f"--validate created {bad_dir}")


def stale_summary(exe, good, other, other_overwrite, directory):
    shutil.rmtree(directory, ignore_errors=True)
    r = run([exe, good])
    check(r.returncode == 0, f"{good}: exit {r.returncode}")
    summary = os.path.join(directory, "summary.json")
    with open(summary, "rb") as f:
        kept = f.read()
    r = run([exe, other])
    check(r.returncode == 2, f"{other} into another input's results: exit "
          f"{r.returncode}, not 2")
    check("holds the results of a run" in r.stderr
          and "Overwrite" in r.stderr,
          "the refusal does not say what the directory holds and how to "
          "replace it")
    with open(summary, "rb") as f:
        check(f.read() == kept, "the refused run changed summary.json")
    r = run([exe, other_overwrite])
    check(r.returncode == 3, f"{other_overwrite}: exit {r.returncode}, not 3")
    check(not os.path.exists(summary),
          "a failed run left the earlier run's summary.json")
    previous = os.path.join(directory, "summary.previous.json")
    check(os.path.exists(previous), "the earlier summary was not kept aside")
    if os.path.exists(previous):
        with open(previous, "rb") as f:
            check(f.read() == kept, "summary.previous.json is not the earlier")


def provenance(exe, directory):
    original = os.path.join(directory, "original.prm")
    check(os.path.exists(original), f"no {original}")
    s = read_json(os.path.join(directory, "summary.json"))
    version = run([exe, "--version"]).stdout.splitlines()
    check(version and s.get("version", "?") in version[0],
          f"summary version {s.get('version')!r} is not --version's")
    for key in ("build_type", "compiler", "instruction_sets", "mpi_ranks"):
        check(key in s, f"summary.json has no {key}")
    check(any(k in s for k in ("threads_per_rank", "nsgs_threads")),
          "summary.json has no thread count")
    if os.path.exists(original):
        r = run([exe, "--validate", original])
        check(r.returncode == 0,
              "original.prm is not accepted as the input of its directory")


def semicolon(exe, base, root):
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    marker = os.path.join(root, "INJECTED")
    directory = os.path.join(root, "out;touch " + marker)
    prm = os.path.join(root, "semicolon.prm")
    with open(prm, "w") as f:
        f.write(f"include {base}\nsubsection Output\n"
                f"  set Directory = {directory}\nend\n")
    r = run([exe, prm], cwd=root)
    check(r.returncode == 0, f"{prm}: exit {r.returncode}")
    check(os.path.isdir(directory), f"no directory {directory!r}")
    check(not os.path.exists(marker), f"{marker} was made by a shell")


def mpi_command(mpiexec, exe, prm):
    return [mpiexec, "-np", "2", exe, prm]


def mpi_environment():
    return dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                OMPI_MCA_rmaps_base_oversubscribe="1")


def mpi_one_message(mpiexec, exe, bad):
    r = run(mpi_command(mpiexec, exe, bad), env=mpi_environment())
    check(r.returncode == 2, f"mpirun: exit {r.returncode}, not 2")
    lines = [t for t in r.stderr.splitlines() if "error:" in t]
    check(len(lines) == 1, f"{len(lines)} error lines, not one")


def interrupt_mpi_run(mpiexec, exe, prm, directory, how):
    shutil.rmtree(directory, ignore_errors=True)
    series = os.path.join(directory, "time_series.csv")
    p = subprocess.Popen(mpi_command(mpiexec, exe, prm),
                         env=mpi_environment(), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None:
        if os.path.exists(series):
            with open(series) as f:
                if len(f.readlines()) >= 3:
                    break
        time.sleep(0.2)
    check(p.poll() is None, "the run ended before it could be interrupted")
    if how == "ranks":
        ranks = subprocess.run(["pgrep", "-f", "-P", str(p.pid), exe],
                               capture_output=True, text=True).stdout.split()
        check(len(ranks) == 2, f"found ranks {ranks}")
        for r in ranks:
            os.kill(int(r), signal.SIGTERM)
    else:
        p.send_signal(signal.SIGUSR1)
    out, err = p.communicate(timeout=300)
    print(out[-1500:])
    print(err[-1500:], file=sys.stderr)
    check(p.returncode == 4, f"mpirun after {how}: exit {p.returncode}, "
          "not 4")
    check(os.path.isdir(os.path.join(directory, "checkpoint")),
          "no checkpoint written")


def mpi_interrupt(mpiexec, exe, prm, directory):
    interrupt_mpi_run(mpiexec, exe, prm, directory, "ranks")
    interrupt_mpi_run(mpiexec, exe, prm, directory, "mpirun")


def main():
    modes = dict(validate=validate, stale_summary=stale_summary,
                 provenance=provenance, semicolon=semicolon,
                 mpi_one_message=mpi_one_message, mpi_interrupt=mpi_interrupt)
    modes[sys.argv[1]](*sys.argv[2:])
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
