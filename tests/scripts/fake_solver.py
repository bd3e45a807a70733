#!/usr/bin/python3
"""A stand-in solver for the study driver's tests, with the command line and
exit codes of slump's executables:

    fake_solver.py FILE.prm             run
    fake_solver.py --validate FILE.prm  check only: exit 0 or 2, no output
    fake_solver.py --version | --help

It reads FILE.prm with its includes (looked up as written, then next to the
including file, as ParameterHandler does), refuses an unknown entry or a
non-positive height with file:line (exit 2), and "runs" for Fake/Run time
seconds in steps of 0.05 s. SIGTERM or SIGINT writes checkpoint.json and
exits 4; a later run with the same input resumes from it (another input:
exit 2). Fake/Exit code = 3 ends the run as a divergence (exit 3, no
summary). At the end it writes summary.json (atomically) with the verdict
of a known boundary: stable iff H0/d < 0.45 Bond. Every start and end is
appended to runs.log in the study's output directory (two levels above the
output directory) with the pid and the step it started from."""
import json
import os
import signal
import sys
import time

KNOWN = {"Column/Height over diameter": "10", "Cohesion/Bond number": "0",
         "Output/Output directory": "out", "Fake/Run time": "0",
         "Fake/Exit code": "0"}
STEP_S = 0.05


class BadInput(Exception):
    pass


def read(path, entries, stack, depth=0):
    if depth > 8:
        raise BadInput(f"{path}: includes nested too deep")
    for number, raw in enumerate(open(path).read().splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        word, _, rest = line.partition(" ")
        if word == "subsection":
            stack.append(rest.strip())
        elif word == "end":
            stack.pop()
        elif word == "include":
            name = rest.strip()
            target = name if os.path.isfile(name) else os.path.join(
                os.path.dirname(path), name)
            read(target, entries, stack, depth + 1)
        elif word == "set":
            key, _, value = rest.partition("=")
            key = "/".join(stack + [key.strip()])
            if key not in KNOWN:
                raise BadInput(f"{path}:{number}: unknown entry '{key}'")
            entries[key] = (value.strip(), f"{path}:{number}")
        else:
            raise BadInput(f"{path}:{number}: cannot parse '{line}'")
    return entries


def parameters(path):
    e = read(path, {}, [])
    p = {k: e.get(k, (v, path))[0] for k, v in KNOWN.items()}
    h = float(p["Column/Height over diameter"])
    if h <= 0:
        where = e["Column/Height over diameter"][1]
        raise BadInput(f"{where}: Column/Height over diameter = {h:g} must "
                       "be > 0")
    return p


def write_json(path, data):
    with open(path + ".tmp", "w") as f:
        json.dump(data, f)
    os.replace(path + ".tmp", path)


def log(out, text):
    path = os.path.join(os.path.dirname(os.path.abspath(out)), "..",
                        "runs.log")
    with open(path, "a") as f:
        f.write(f"{text} pid={os.getpid()} t={time.time():.3f}\n")


stop = []


def run(p):
    out = p["Output/Output directory"]
    h, bond = float(p["Column/Height over diameter"]), \
        float(p["Cohesion/Bond number"])
    os.makedirs(out, exist_ok=True)
    checkpoint = os.path.join(out, "checkpoint.json")
    identity = {k: v for k, v in p.items() if k != "Output/Output directory"}
    step = 0
    if os.path.exists(checkpoint):
        saved = json.load(open(checkpoint))
        if saved["input"] != identity:
            raise BadInput(f"{checkpoint} was made with other parameters")
        step = saved["step"]
    log(out, f"start {h:g} {bond:g} from={step}")
    signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
    signal.signal(signal.SIGINT, lambda *a: stop.append(1))
    steps = round(float(p["Fake/Run time"]) / STEP_S)
    t0 = time.time()
    while step < steps:
        if stop:
            write_json(checkpoint, dict(input=identity, step=step))
            log(out, f"interrupted {h:g} {bond:g} at={step}")
            print(f"interrupted at step {step}: checkpoint written")
            return 4
        time.sleep(STEP_S)
        step += 1
    if p["Fake/Exit code"] == "3":
        print("fake-solver: error: divergence at step 3", file=sys.stderr)
        return 3
    stable = h < 0.45 * bond
    write_json(os.path.join(out, "summary.json"), dict(
        case="fake", stable=stable, H0_over_d=h, bond=bond,
        dX=0.01 if stable else 0.5, dY=0.01 if stable else 0.4,
        Zc=bond / 100., phi=0.8, n_steps=steps,
        wall_time_s=time.time() - t0))
    log(out, f"end {h:g} {bond:g}")
    return 0


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    if argv[0] == "--version":
        print("fake-solver 1.0")
        return 0
    try:
        if argv[0] == "--validate":
            parameters(argv[1])
            return 0
        return run(parameters(argv[0]))
    except BadInput as e:
        print(f"fake-solver: error: {e}", file=sys.stderr)
        return 2


sys.exit(main(sys.argv[1:]))
