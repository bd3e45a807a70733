"""What a case directory holds and whether its result can be reused.

Beside the solver's output, a case directory holds case.prm (the file the
solver runs), input.prm (the fully expanded input: the base file with its
includes resolved and the case's entries, as one flat file) and case.json:

    {"format": 1, "fingerprint": ..., "input": {entry: value},
     "executable": {path, sha256, size, mtime_ns, version},
     "overrides": {...}, "status": "running" | "finished" | "interrupted"
     | "failed", "summary_sha256": ..., "attempts": [{worker, host, pid,
     start, end, exit_code}, ...]}

A result is accepted only if case.json has the case's fingerprint, says
finished, and names the SHA-256 of the summary.json beside it: a summary
left by another input, by a run that did not finish, or written after the
record, is never taken for the case's result. This module is used by the
driver (to skip finished cases) and by the task on a worker (which checks
again under the case's lock before running)."""
import hashlib
import json
import os

FORMAT = 1
RECORD = "case.json"
SUMMARY = "summary.json"
LOCK = ".lock"


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def read(directory):
    """case.json of a directory, or None."""
    try:
        with open(os.path.join(directory, RECORD)) as f:
            record = json.load(f)
        return record if record.get("format") == FORMAT else None
    except (OSError, ValueError):
        return None


def write(directory, record):
    """Write case.json atomically."""
    path = os.path.join(directory, RECORD)
    with open(path + ".tmp", "w") as f:
        json.dump(record, f, indent=1, sort_keys=True)
    os.replace(path + ".tmp", path)


def write_text(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def finished_summary(directory, fingerprint):
    """The summary of the case's finished result, or None if the directory
    holds none for this fingerprint."""
    record = read(directory)
    if (not record or record.get("fingerprint") != fingerprint
            or record.get("status") != "finished"):
        return None
    path = os.path.join(directory, SUMMARY)
    try:
        if file_sha256(path) != record.get("summary_sha256"):
            return None
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def holds_other_input(directory, fingerprint):
    """True if the directory holds files of a run whose input is not the
    case's (another fingerprint, or no record of its input at all)."""
    if not os.path.isdir(directory):
        return False
    if any(n != LOCK for n in os.listdir(directory)):
        record = read(directory)
        return not record or record.get("fingerprint") != fingerprint
    return False


def differences(old, new, limit=4):
    """'entry: old -> new' for the entries in which two inputs differ."""
    keys = sorted(set(old) | set(new))
    diff = [f"{k}: {old.get(k, '(unset)')} -> {new.get(k, '(unset)')}"
            for k in keys if old.get(k) != new.get(k)]
    if len(diff) > limit:
        diff = diff[:limit] + [f"and {len(diff) - limit} more"]
    return diff
