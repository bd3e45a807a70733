"""A study file: what to run (Executable, base file, how many cores a case
needs), where (Output directory), which cases (Mode, Grid, Fixed,
Bisection) and which figures. Every entry is checked here, before anything
runs; a bad one is named with its file:line."""
import os

from . import executable, prm
from .errors import StudyError

# entry -> default (None: required)
STUDY_ENTRIES = {
    "Study/Executable": None,
    "Study/Base parameter file": None,
    "Study/Output directory": None,
    "Study/Name": "",
    "Study/Jobs": "0",
    "Study/Mode": "grid",
    "Study/Figures": "",
    "Study/Output entry": "Output/Output directory",
    "Study/Timeout": "0",
    "Study/MPI ranks": "1",
    "Study/MPI launcher": "mpirun",
    "Study/Cores per case": "0",
    "Bisection/Parameter": None,
    "Bisection/Stable bound": None,
    "Bisection/Unstable bound": None,
    "Bisection/Relative tolerance": "0.02",
}


class StudyFile:
    """The checked entries of a study file.

    Attributes: path, name, base, output, mode, figures, output_entry,
    timeout (s or None), jobs (0: as many as the workers' cores allow),
    mpi_ranks, mpi_launcher, cores_per_case, grid and fixed ({entry:
    text}), bisection (dict or None), executable (an Executable)."""

    def __init__(self, path, build_dir, jobs=None):
        self.path = os.path.abspath(path)
        try:
            self.entries = prm.read_entries(self.path)
        except prm.PrmError as e:
            raise StudyError(str(e))
        for key, (_, where) in self.entries.items():
            if not (key in STUDY_ENTRIES or key.startswith(("Grid/",
                                                            "Fixed/"))):
                raise StudyError(f"{where}: unknown entry '{key}' (known: "
                                 f"{', '.join(STUDY_ENTRIES)}, Grid/..., "
                                 "Fixed/...)")
        here = os.path.dirname(self.path)
        self.name = self.get("Study/Name") or os.path.splitext(
            os.path.basename(self.path))[0]
        self.base = os.path.normpath(os.path.join(
            here, self.get("Study/Base parameter file")))
        if not os.path.isfile(self.base):
            raise StudyError(f"{self.where('Study/Base parameter file')}: "
                             f"{self.base} does not exist")
        self.output = os.path.abspath(self.get("Study/Output directory"))
        self.mode = self.choice("Study/Mode", ("grid", "bisection"))
        self.figures = [f.strip() for f in self.get("Study/Figures").split(",")
                        if f.strip()]
        self.check_figures()
        self.output_entry = self.get("Study/Output entry")
        self.timeout = self.number("Study/Timeout", float, minimum=0) or None
        self.jobs = (self.number("Study/Jobs", int, minimum=0) if jobs is None
                     else self.option_jobs(jobs))
        self.mpi_ranks = self.number("Study/MPI ranks", int, minimum=1)
        self.mpi_launcher = self.get("Study/MPI launcher").split()
        self.cores_per_case = (self.number("Study/Cores per case", int,
                                           minimum=0) or self.mpi_ranks)
        self.grid = {k[len("Grid/"):]: v for k, (v, _) in self.entries.items()
                     if k.startswith("Grid/")}
        self.fixed = {k[len("Fixed/"):]: v for k, (v, _) in
                      self.entries.items() if k.startswith("Fixed/")}
        self.bisection = self.read_bisection() if self.mode == "bisection" \
            else None
        self.executable = executable.Executable(executable.resolve(
            self.get("Study/Executable"), self.where("Study/Executable"), here,
            build_dir))

    # ------------------------------------------------------------ entries
    def where(self, key):
        return self.entries[key][1] if key in self.entries else self.path

    def get(self, key):
        if key in self.entries:
            return self.entries[key][0]
        if STUDY_ENTRIES[key] is None:
            raise StudyError(f"{self.path}: missing entry '{key}'")
        return STUDY_ENTRIES[key]

    def number(self, key, kind, minimum):
        text = self.get(key)
        try:
            value = kind(text)
        except ValueError:
            raise StudyError(f"{self.where(key)}: {key} = {text}: not "
                             f"{'an integer' if kind is int else 'a number'}")
        if value < minimum:
            raise StudyError(f"{self.where(key)}: {key} = {text}: must be >= "
                             f"{minimum}")
        return value

    def choice(self, key, allowed):
        value = self.get(key)
        if value not in allowed:
            raise StudyError(f"{self.where(key)}: {key} = {value}: must be "
                             f"{' or '.join(allowed)}")
        return value

    @staticmethod
    def option_jobs(text):
        try:
            jobs = int(text)
        except ValueError:
            jobs = -1
        if jobs < 0:
            raise StudyError(f"--jobs {text}: must be an integer >= 0")
        return jobs

    def check_figures(self):
        if not self.figures:
            return
        import slump_figures
        for fig in self.figures:
            if fig not in slump_figures.FIGURES:
                raise StudyError(
                    f"{self.where('Study/Figures')}: unknown figure '{fig}' "
                    f"(known: {', '.join(sorted(slump_figures.FIGURES))})")

    def read_bisection(self):
        b = dict(parameter=self.get("Bisection/Parameter"))
        for name, key in (("stable", "Bisection/Stable bound"),
                          ("unstable", "Bisection/Unstable bound"),
                          ("tolerance", "Bisection/Relative tolerance")):
            b[name] = self.number(key, float, minimum=-float("inf"))
        if b["tolerance"] <= 0:
            raise StudyError(f"{self.where('Bisection/Relative tolerance')}: "
                             "Bisection/Relative tolerance must be > 0")
        if b["stable"] == b["unstable"]:
            raise StudyError(f"{self.where('Bisection/Unstable bound')}: the "
                             "stable and unstable bounds are equal")
        return b
