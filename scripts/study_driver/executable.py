"""The solver a study runs: where it is, what it is (its identity, kept with
every result), and what it can do (from its --help)."""
import hashlib
import os
import shutil
import subprocess

from .errors import StudyError

# slump's executables by name, and the build sub-directory of each.
SLUMP_EXECUTABLES = {"slump-dem": "dem", "slump-fem": "fem",
                     "slump-theory": "common"}


def resolve(name, where, study_dir, build_dir):
    """The absolute path of the study's Executable: one of slump's (in the
    build directory), a path (relative to the study file) or a command on
    PATH. where is the entry's file:line, for the message."""
    if name in SLUMP_EXECUTABLES:
        path = os.path.join(build_dir, SLUMP_EXECUTABLES[name], name)
        if not os.access(path, os.X_OK):
            raise StudyError(
                f"{where}: Study/Executable = {name}: {path} not found: build "
                "slump first (bash scripts/setup.sh build) or name the build "
                "directory with --build-dir")
        return path
    if os.sep in name:
        path = os.path.normpath(os.path.join(study_dir, name))
    else:
        path = shutil.which(name) or ""
    if not path or not os.path.isfile(path) or not os.access(path, os.X_OK):
        raise StudyError(
            f"{where}: Study/Executable = {name}: not one of slump's "
            f"executables ({', '.join(sorted(SLUMP_EXECUTABLES))}) and no "
            "executable file of that name")
    return path


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


class Executable:
    """A solver executable: path, identity and capabilities.

    identity() is what a result records of the program that produced it:
    the SHA-256 of the file, its size and modification time (what a worker
    checks cheaply before running it) and its --version line when it has
    one. supports(option) tells whether --help documents an option (the
    study validates its cases with --validate when it does)."""

    def __init__(self, path):
        self.path = path
        self._help = None
        self._identity = None

    def help_text(self):
        if self._help is None:
            try:
                r = subprocess.run([self.path, "--help"], capture_output=True,
                                   text=True, timeout=60)
                self._help = r.stdout + r.stderr
            except (OSError, subprocess.TimeoutExpired) as e:
                raise StudyError(f"{self.path} --help failed: {e}")
        return self._help

    def supports(self, option):
        return option in self.help_text()

    def identity(self):
        if self._identity is None:
            st = os.stat(self.path)
            version = ""
            if self.supports("--version"):
                r = subprocess.run([self.path, "--version"],
                                   capture_output=True, text=True, timeout=60)
                version = r.stdout.strip()
            self._identity = dict(path=self.path, sha256=_sha256(self.path),
                                  size=st.st_size, mtime_ns=st.st_mtime_ns,
                                  version=version)
        return self._identity
