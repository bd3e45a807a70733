"""The cases of a study: the grid (cartesian product, '@' followers, '='
formulas, '$' study variables) and, for each case, its directory, the case
file it runs and the fully expanded input that defines its result."""
import hashlib
import itertools
import json
import os
import re

from . import prm
from .errors import StudyError


def grid_cases(study):
    """List of {parameter: value} for the grid (product of the free lists;
    '@X' entries follow X, '@X*2' scale it)."""
    free = {k: [x.strip() for x in v.split(",") if x.strip()]
            for k, v in study.grid.items() if not v.startswith(("@", "="))}
    bound = {k: v[1:] for k, v in study.grid.items() if v.startswith("@")}
    for k, v in free.items():
        if not v:
            raise StudyError(f"{study.where('Grid/' + k)}: Grid/{k} has no "
                             "values")
    keys = list(free)
    cases = []
    for combo in itertools.product(*(free[k] for k in keys)):
        case = dict(zip(keys, combo))
        for k, expr in bound.items():
            m = re.match(r"(.+?)\s*(\*\s*([0-9.eE+-]+))?$", expr)
            src = m.group(1)
            if src not in case:
                raise StudyError(f"{study.where('Grid/' + k)}: Grid/{k} "
                                 f"follows unknown parameter '{src}'")
            value = case[src]
            if m.group(3):
                value = prm.format_value(float(value) * float(m.group(3)))
            case[k] = value
        cases.append(case)
    return cases or [{}]


def derive(study, case):
    """The case with the "= EXPR" entries of Grid and Fixed evaluated."""
    case = dict(case)
    formulas = {k: v[1:] for k, v in list(study.grid.items()) +
                list(study.fixed.items()) if v.startswith("=")}
    known = dict(study.fixed)
    known.update(case)
    for k, expr in formulas.items():
        def value(m):
            name = m.group(1)
            if name not in known or str(known[name]).startswith("="):
                raise StudyError(f"{study.path}: {k} = {expr}: unknown "
                                 f"parameter '{name}'")
            try:
                return repr(float(known[name]))
            except ValueError:
                raise StudyError(f"{study.path}: {k} = {expr}: '{name}' = "
                                 f"{known[name]} is not a number")
        text = re.sub(r"\{([^}]*)\}", value, expr)
        if not re.fullmatch(r"[0-9eE.+\-*/() ]+", text):
            raise StudyError(f"{study.path}: {k} = {expr}: only numbers, "
                             "+ - * / ( ) and {parameters} are allowed")
        try:
            case[k] = prm.format_value(eval(text, {"__builtins__": {}}))
        except (SyntaxError, ZeroDivisionError) as e:
            raise StudyError(f"{study.path}: {k} = {expr}: {e}")
    return case


class Case:
    """One run of a study.

    overrides: the swept (and derived) values that name the case;
    directory: <Output directory>/cases/<label>_<hash of overrides>;
    text: case.prm, which includes the base file and sets the Fixed and
    swept entries and the output directory; entries: the fully expanded
    input (what ParameterHandler reads from case.prm in the case
    directory); fingerprint: a hash of the expanded input (the output
    directory left out: it is the directory that holds the result) and of
    the executable's identity. A result is reused only under the same
    fingerprint."""

    def __init__(self, study, overrides):
        self.study = study
        self.overrides = derive(study, overrides)
        self.directory = self.case_directory(study.output, self.overrides)
        self.name = os.path.basename(self.directory)
        self.text = self.case_text(self.directory)
        self.entries = self.expanded_input(self.directory)
        input_entries = {k: v for k, v in self.entries.items()
                         if k != study.output_entry}
        identity = study.executable.identity()
        self.fingerprint = hashlib.sha256(json.dumps(dict(
            input=input_entries, executable=dict(
                sha256=identity["sha256"], version=identity["version"])),
            sort_keys=True).encode()).hexdigest()

    @staticmethod
    def case_directory(output, overrides):
        text = json.dumps(overrides, sort_keys=True)
        tag = hashlib.sha1(text.encode()).hexdigest()[:8]
        label = "_".join(f"{k.split('/')[-1]}={v}"
                         for k, v in overrides.items())
        label = re.sub(r"[^A-Za-z0-9=._-]+", "", label.replace(" ", ""))[:80]
        return os.path.join(output, "cases",
                            f"{label}_{tag}" if label else tag)

    def case_text(self, output_directory):
        """case.prm with its output going to output_directory."""
        s = self.study
        entries = {k: v for k, v in s.fixed.items() if not v.startswith("=")}
        entries.update(self.overrides)
        entries = {k: v for k, v in entries.items() if not k.startswith("$")}
        entries[s.output_entry] = output_directory
        return (f"# case of study {s.name}; generated by slump_study.py\n"
                f"include {s.base}\n" + prm.override_text(entries))

    def expanded_input(self, directory):
        """{entry: value} that the solver reads from case.prm in the case
        directory (includes resolved from there, as it resolves them)."""
        try:
            entries = prm.expand(self.study.base, cwd=directory)
        except prm.PrmError as e:
            raise StudyError(str(e))
        for key, value in self.overrides.items():
            if not key.startswith("$"):
                entries[key] = value
        for key, value in self.study.fixed.items():
            if not value.startswith("=") and key not in self.overrides:
                entries[key] = value
        entries[self.study.output_entry] = directory
        return entries

    def label(self):
        """The swept values, for progress lines."""
        return ", ".join(f"{k.split('/')[-1]}={v}"
                         for k, v in self.overrides.items()) or self.name
