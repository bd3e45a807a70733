"""deal.II parameter files (subsection / set / end / include) as the study
driver reads and writes them.

A study file is read with read_entries(); a case's fully expanded input,
the base file with every include resolved and the case's own entries on
top, is expand()ed the way ParameterHandler reads it: '#' starts a comment,
a trailing '\\' continues a line, a later `set` of an entry overrides an
earlier one, and an include is looked up as written, then next to the
including file."""
import os
import re

MAX_INCLUDE_DEPTH = 16


class PrmError(Exception):
    """A parameter file that cannot be read, with its file:line."""


def _logical_lines(path):
    """(line number, text) of the logical lines of a file: comments
    removed, continuations joined, blank lines dropped."""
    try:
        with open(path) as f:
            raw = f.read().splitlines()
    except OSError as e:
        raise PrmError(f"cannot read {path}: {e.strerror}")
    joined, first = "", 0
    for number, line in enumerate(raw, 1):
        if not joined:
            first = number
        line = line.split("#", 1)[0].strip()
        if line.endswith("\\"):
            joined += line[:-1] + " "
            continue
        line = (joined + line).strip()
        joined = ""
        if line:
            yield first, line


def _keyword(line, word):
    return line == word or line.startswith(word + " ") or \
        line.startswith(word + "\t")


def _walk(path, stack, entries, depth, follow_includes, cwd=None):
    if depth > MAX_INCLUDE_DEPTH:
        raise PrmError(f"{path}: includes nested deeper than "
                       f"{MAX_INCLUDE_DEPTH} (does a file include itself?)")
    for number, line in _logical_lines(path):
        where = f"{path}:{number}"
        if _keyword(line, "subsection"):
            stack.append(line[len("subsection"):].strip())
        elif _keyword(line, "end"):
            if not stack:
                raise PrmError(f"{where}: 'end' without subsection")
            stack.pop()
        elif _keyword(line, "set"):
            m = re.match(r"set\s+(.+?)\s*=\s*(.*)$", line)
            if not m:
                raise PrmError(f"{where}: malformed line: {line}")
            entries["/".join(stack + [m.group(1)])] = (m.group(2).strip(),
                                                       where)
        elif _keyword(line, "include") and follow_includes:
            name = line[len("include"):].strip()
            target = os.path.join(cwd or os.getcwd(), name)
            if not os.path.isfile(target):
                target = os.path.join(os.path.dirname(path), name)
            if not os.path.isfile(target):
                raise PrmError(f"{where}: included file '{name}' not found")
            _walk(target, stack, entries, depth + 1, True, cwd)
        else:
            raise PrmError(f"{where}: cannot parse: {line}")
    return entries


def read_entries(path):
    """{"Sub/Sub/Entry": (value, "file:line")} of one file (no includes)."""
    stack = []
    entries = _walk(path, stack, {}, 0, follow_includes=False)
    if stack:
        raise PrmError(f"{path}: subsection {'/'.join(stack)} not closed")
    return entries


def expand(path, cwd=None):
    """{"Sub/Sub/Entry": value} that ParameterHandler would read from
    path in the directory cwd (default: the current one), includes
    resolved (relative to cwd first, then to the including file, as
    ParameterHandler does)."""
    stack = []
    entries = _walk(path, stack, {}, 0, follow_includes=True, cwd=cwd)
    if stack:
        raise PrmError(f"{path}: subsection {'/'.join(stack)} not closed")
    return {k: v for k, (v, _) in entries.items()}


def override_text(overrides):
    """Nested subsection/set text for {"A/B/Entry": value}."""
    out = []
    for key, value in overrides.items():
        *subs, entry = key.split("/")
        for depth, s in enumerate(subs):
            out.append("  " * depth + f"subsection {s}")
        out.append("  " * len(subs) + f"set {entry} = {value}")
        for depth in reversed(range(len(subs))):
            out.append("  " * depth + "end")
    return "\n".join(out) + "\n"


def expanded_text(entries):
    """The fully expanded input as one .prm without includes (entries
    sorted, one subsection block per section), the form kept beside a
    case's results."""
    out, open_path = [], []
    for key in sorted(entries, key=lambda k: k.split("/")):
        *subs, entry = key.split("/")
        common = 0
        while (common < min(len(subs), len(open_path))
               and subs[common] == open_path[common]):
            common += 1
        for depth in reversed(range(common, len(open_path))):
            out.append("  " * depth + "end")
        for depth in range(common, len(subs)):
            out.append("  " * depth + f"subsection {subs[depth]}")
        open_path = subs
        out.append("  " * len(subs) + f"set {entry} = {entries[key]}")
    for depth in reversed(range(len(open_path))):
        out.append("  " * depth + "end")
    return "\n".join(out) + "\n"


def format_value(v):
    """A swept or computed value as written into a case file."""
    if isinstance(v, float):
        return repr(round(v, 12))
    return str(v)
