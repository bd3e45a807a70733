"""Check every case before any runs: when the solver has a check-only mode
(`--validate FILE.prm` in its --help: parse, check every entry and the
geometry, exit 0 or 2 without writing output), each case file is checked
with it, as a task on the study's workers (so a cluster checks a large
study in parallel), and the study is refused (exit 2) if one fails, naming
the case and the solver's message.

A case is checked as it will run, with two differences that keep earlier
results intact: its output directory is a fresh one under
<Output directory>/.validate/, and so is the directory it is checked from
(at the depth of the case directories, so that relative paths in the input
mean the same). A case that passed is remembered by its fingerprint
(<Output directory>/validated.json), so a resumed study checks only what
is new."""
import json
import os
import shutil

from .errors import StudyError

TIMEOUT_S = 120.0


def _spec(study, case, root):
    where = os.path.join(root, "cases", case.name)
    return dict(executable=study.executable.path, directory=where,
                text=case.case_text(os.path.join(where, "output")),
                case_file=os.path.join(case.directory, "case.prm"),
                timeout=TIMEOUT_S)


def _read_passed(path):
    try:
        with open(path) as f:
            return set(json.load(f))
    except (OSError, ValueError):
        return set()


def validate(study, cases, engine, say):
    """Refuse the study if a case does not pass the solver's --validate."""
    if not cases or not study.executable.supports("--validate"):
        return
    memo = os.path.join(study.output, "validated.json")
    passed = _read_passed(memo)
    todo = [c for c in cases if c.fingerprint not in passed]
    if not todo:
        return
    root = os.path.join(study.output, ".validate")
    shutil.rmtree(root, ignore_errors=True)
    try:
        messages = engine.map_checks([_spec(study, c, root) for c in todo])
    finally:
        shutil.rmtree(root, ignore_errors=True)
    problems = [(c, m) for c, m in zip(todo, messages) if m]
    passed |= {c.fingerprint for c, m in zip(todo, messages) if not m}
    with open(memo + ".tmp", "w") as f:
        json.dump(sorted(passed), f)
    os.replace(memo + ".tmp", memo)
    say(f"{len(todo)} case{'s' if len(todo) != 1 else ''} checked with "
        f"{os.path.basename(study.executable.path)} --validate"
        + (f": {len(problems)} refused" if problems else ""))
    if problems:
        shown = "\n".join(f"  case {c.name} ({c.label()}): {p}"
                          for c, p in problems[:10])
        more = (f"\n  and {len(problems) - 10} more" if len(problems) > 10
                else "")
        raise StudyError(f"{study.path}: {len(problems)} case"
                         f"{'s' if len(problems) > 1 else ''} (of "
                         f"{len(todo)} to run) fail {study.executable.path} "
                         f"--validate; nothing was run:\n{shown}{more}")
