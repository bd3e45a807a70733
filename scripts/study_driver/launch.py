"""How a case is launched: its command line (the solver, under the MPI
launcher when the study asks for several ranks), its environment and the
task spec that case_task.run_case receives."""
import os

from . import prm

# Open MPI refuses to run as root without these (the README's set-up runs
# as root; a case on several ranks must run there too).
ROOT_MPI_ENVIRONMENT = {"OMPI_ALLOW_RUN_AS_ROOT": "1",
                        "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
LOCK_TIMEOUT_S = 600.0   # wait for an earlier attempt's solver to exit


def command(study):
    """The solver's command line; "{prm}" stands for the case file."""
    exe = study.executable.path
    if study.mpi_ranks > 1:
        return study.mpi_launcher + ["-np", str(study.mpi_ranks), exe,
                                     "{prm}"]
    return [exe, "{prm}"]


def environment(study):
    if study.mpi_ranks > 1 and os.geteuid() == 0:
        return dict(ROOT_MPI_ENVIRONMENT)
    return {}


def case_spec(study, case, stop_event="", topic=""):
    """The plain-value description of a case that a worker runs."""
    return dict(name=case.name, directory=case.directory, text=case.text,
                input=case.entries, input_text=prm.expanded_text(case.entries),
                fingerprint=case.fingerprint,
                executable=study.executable.identity(),
                overrides=case.overrides, command=command(study),
                environment=environment(study), timeout=study.timeout,
                stop_event=stop_event, topic=topic,
                lock_timeout=LOCK_TIMEOUT_S)
