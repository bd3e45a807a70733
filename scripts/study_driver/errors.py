"""The study driver's errors, each mapped to the exit code of the command
line (the solvers' convention: 2 bad input, 4 interrupted)."""


class StudyError(Exception):
    """Bad input: a study file, a case or the command line (exit 2). The
    message names the file, the line and the entry where there is one."""
    exit_code = 2


class StudyInterrupted(Exception):
    """The study was stopped (Ctrl-C): what was finished is written, a rerun
    resumes (exit 4)."""
    exit_code = 4
