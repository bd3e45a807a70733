#!/usr/bin/python3
"""Validation tests of the two-phase column collapse (tests/fem/column).

    column_test.py run     EXE BASE.prm OUT [--np N] [--set SECTION/ENTRY=VALUE]...
    column_test.py stable  OUT TOLERANCE [--early T]
    column_test.py dry     OUT LOW HIGH
    column_test.py cohesive OUT ANGLE_TOLERANCE DEFORMATION_TOLERANCE AREA_TOLERANCE
    column_test.py compare OUT_A OUT_B TOLERANCE
    column_test.py restart EXE BASE.prm OUT [--set ...]

'run' writes BASE.prm with the overrides into OUT/test.prm (an override
names an entry by its subsection path; an entry absent from BASE.prm is
added to its subsection, and the solver rejects an undeclared one, so a
renamed parameter cannot silently leave a test at its default) and runs the
solver on it. The other commands assert the physical numbers of finished
runs; each tolerance is justified in tests/fem/column/CMakeLists.txt.
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def override(text, settings):
    """Replace 'set ENTRY = ...' inside the subsection path of each setting."""
    lines = text.splitlines()
    for key, value in settings:
        path = key.split("/")
        section, entry = path[:-1], path[-1]
        stack, done = [], False
        for i, line in enumerate(lines):
            words = line.split()
            if not words:
                continue
            if words[0] == "subsection":
                stack.append(" ".join(words[1:]))
            elif words[0] == "end":
                stack.pop()
            elif words[0] == "set" and stack == section:
                name = line.split("=", 1)[0].split(None, 1)[1].strip()
                if name == entry:
                    lines[i] = "%sset %s = %s" % (
                        " " * (len(line) - len(line.lstrip())), entry, value)
                    done = True
        if not done:
            # Not in the base file: add it to its subsection (the solver's
            # ParameterHandler rejects an undeclared entry, naming it).
            stack, end = [], None
            for i, line in enumerate(lines):
                words = line.split()
                if words and words[0] == "subsection":
                    stack.append(" ".join(words[1:]))
                elif words and words[0] == "end":
                    if stack == section and end is None:
                        end = i
                    stack.pop()
            entry_line = "set %s = %s" % (entry, value)
            if end is not None:
                lines.insert(end, "  " + entry_line)
            else:
                lines += ["subsection %s" % s for s in section] + [entry_line]
                lines += ["end"] * len(section)
    return "\n".join(lines) + "\n"


def parse_sets(args):
    settings, rest, np = [], [], 1
    i = 0
    while i < len(args):
        if args[i] == "--set":
            key, value = args[i + 1].split("=", 1)
            settings.append((key.strip(), value.strip()))
            i += 2
        elif args[i] == "--np":
            np = int(args[i + 1])
            i += 2
        else:
            rest.append(args[i])
            i += 1
    return settings, rest, np


def write_prm(base, out, settings):
    with open(base) as f:
        text = f.read()
    settings = settings + [("Output/Directory", out)]
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "test.prm")
    with open(path, "w") as f:
        f.write(override(text, settings))
    return path


def command(exe, prm, np):
    if np > 1:
        return ["mpirun", "-np", str(np), "--oversubscribe", exe, prm]
    return [exe, prm]


def summary(out):
    path = os.path.join(out, "summary.json")
    if not os.path.exists(path):
        fail("no summary.json in " + out)
    with open(path) as f:
        return json.load(f)


def series(out):
    with open(os.path.join(out, "time_series.csv")) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def main():
    mode, args = sys.argv[1], sys.argv[2:]
    if mode == "run":
        settings, rest, np = parse_sets(args)
        exe, base, out = rest
        shutil.rmtree(out, ignore_errors=True)
        prm = write_prm(base, out, settings)
        r = subprocess.run(command(exe, prm, np))
        if r.returncode != 0:
            fail("the run exited with %d" % r.returncode)
        s = summary(out)
        print("run %s: t_end %.4g, runout %.6f, height %.4f, verdict %s, "
              "rupture %s deg, area drift %.2e, wall %.1f s"
              % (out, s["t_end"], s["runout_final"], s["height_final"],
                 s["verdict"], s["rupture_angle_deg"], s["area_drift"],
                 s["wall_time_s"]))
        return 0

    if mode == "stable":
        out, tol = args[0], float(args[1])
        s, rows = summary(out), series(out)
        H0 = s["height_initial"]
        x0, h0 = rows[0]["runout"], rows[0]["height"]
        front = max(abs(r["runout"] - x0) for r in rows)
        top = max(abs(r["height"] - h0) for r in rows)
        print("stable column: front moved %.3e, top %.3e, material %.3e "
              "(H0 = %g), tolerance %.3e H0, verdict %s at t = %.3g"
              % (front, top, s["max_displacement"], H0, tol, s["verdict"],
                 s["t_end"]))
        if max(front, top) > tol * H0:
            fail("the stable column moved by more than %g H0" % tol)
        if s["verdict"] == "collapse" or s["stable"] is not True:
            fail("verdict %s" % s["verdict"])
        if "--early" in args:
            limit = float(args[args.index("--early") + 1])
            if s["verdict"] != "stable" or s["stop_reason"] != "stable verdict":
                fail("no early 'stable' verdict (stop: %s)" % s["stop_reason"])
            if s["t_end"] > limit:
                fail("decided only at t = %g > %g" % (s["t_end"], limit))
        return 0

    if mode == "dry":
        out, low, high = args[0], float(args[1]), float(args[2])
        s = summary(out)
        R0 = s["runout_initial"]
        spread = (s["runout_final"] - R0) / R0
        print("dry column: (R_inf - R0)/R0 = %.4f (band [%g, %g]), verdict %s"
              % (spread, low, high, s["verdict"]))
        if s["verdict"] != "collapse":
            fail("the dry column did not collapse")
        if not low <= spread <= high:
            fail("runout outside the band")
        return 0

    if mode == "cohesive":
        out = args[0]
        angle_tol, deform_tol, area_tol = map(float, args[1:4])
        s = summary(out)
        print("cohesive column: verdict %s, rupture angle %s deg (Eq. 5: %.2f), "
              "corner rms deformation %s of its size %s, area drift %.3e"
              % (s["verdict"], s["rupture_angle_deg"], s["rupture_angle_eq5_deg"],
                 s["corner_rms_deformation"], s["corner_rms_size"],
                 s["area_drift"]))
        if s["verdict"] != "collapse":
            fail("the reference column did not collapse")
        if s["rupture_angle_deg"] is None:
            fail("no rupture angle measured")
        if abs(s["rupture_angle_deg"] - s["rupture_angle_eq5_deg"]) > angle_tol:
            fail("rupture angle more than %g deg from Eq. 5" % angle_tol)
        if s["corner_rms_deformation"] is None:
            fail("corner deformation not measured")
        if s["corner_rms_deformation"] > deform_tol * s["corner_rms_size"]:
            fail("the corner above the rupture line deformed")
        if s["corner_translation"] < 0.1 * s["height_initial"]:
            fail("the corner did not slide (translation %g)"
                 % s["corner_translation"])
        if abs(s["area_drift"]) > area_tol:
            fail("granular area drift above %g" % area_tol)
        return 0

    if mode == "compare":
        a, b, tol = summary(args[0]), summary(args[1]), float(args[2])
        d = abs(a["runout_final"] - b["runout_final"])
        print("runout %.10f (%d rank(s)) vs %.10f (%d rank(s)): |diff| = %.3e,"
              " tolerance %g" % (a["runout_final"], a["mpi_ranks"],
                                 b["runout_final"], b["mpi_ranks"], d, tol))
        if abs(a["t_end"] - b["t_end"]) > 1e-12:
            fail("different end times")
        if d > tol:
            fail("runouts differ")
        return 0

    if mode == "restart":
        settings, rest, np = parse_sets(args)
        exe, base, out = rest
        shutil.rmtree(out, ignore_errors=True)
        ref = os.path.join(out, "uninterrupted")
        killed = os.path.join(out, "killed")
        termed = os.path.join(out, "terminated")
        # 1. The uninterrupted run.
        prm = write_prm(base, ref, settings)
        if subprocess.run(command(exe, prm, np)).returncode != 0:
            fail("uninterrupted run failed")
        # 2. SIGKILL once the second checkpoint is complete, then resume.
        prm = write_prm(base, killed, settings)
        p = subprocess.Popen(command(exe, prm, np))
        state = os.path.join(killed, "checkpoint", "b", "state.txt")
        t0 = time.time()
        while not os.path.exists(state) and p.poll() is None:
            time.sleep(0.05)
            if time.time() - t0 > 300:
                p.kill()
                fail("no checkpoint written")
        if p.poll() is not None:
            fail("the run ended before it could be killed")
        time.sleep(0.3)
        p.send_signal(signal.SIGKILL)
        p.wait()
        if os.path.exists(os.path.join(killed, "summary.json")):
            fail("the killed run wrote a summary")
        r = subprocess.run(command(exe, prm, np))
        if r.returncode != 0:
            fail("resumed run failed with %d" % r.returncode)
        a, b = summary(ref), summary(killed)
        d = abs(a["runout_final"] - b["runout_final"])
        print("SIGKILL + resume: runout %.12f vs %.12f uninterrupted, |diff| "
              "%.3e (tolerance 1e-8), resumed = %s"
              % (b["runout_final"], a["runout_final"], d, b["resumed"]))
        if not b["resumed"]:
            fail("the second run did not resume")
        if d > 1e-8 or a["n_steps"] != b["n_steps"]:
            fail("the resumed run does not reproduce the runout")
        # 3. SIGTERM: a checkpoint, exit code 4, then resumable.
        prm = write_prm(base, termed, settings)
        p = subprocess.Popen(command(exe, prm, np))
        csvfile = os.path.join(termed, "time_series.csv")
        while p.poll() is None:
            time.sleep(0.05)
            if os.path.exists(csvfile) and len(open(csvfile).readlines()) > 6:
                break
        if p.poll() is not None:
            fail("the run ended before SIGTERM")
        p.send_signal(signal.SIGTERM)
        code = p.wait()
        print("SIGTERM: exit code %d" % code)
        if code != 4:
            fail("SIGTERM must give exit code 4")
        if not os.path.exists(os.path.join(termed, "checkpoint", "last")):
            fail("no checkpoint after SIGTERM")
        if os.path.exists(os.path.join(termed, "summary.json")):
            fail("an interrupted run wrote summary.json")
        r = subprocess.run(command(exe, prm, np))
        c = summary(termed)
        if r.returncode != 0 or not c["resumed"]:
            fail("resuming after SIGTERM failed")
        # The SIGTERM checkpoint falls between the periodic ones; both BDF2
        # histories and the step-size state are restored exactly, so the
        # resumed run repeats the uninterrupted one (to round-off of the
        # serialised mesh transfer, far below 1e-8).
        d = abs(c["runout_final"] - a["runout_final"])
        print("SIGTERM + resume: runout %.12f vs %.12f uninterrupted, |diff| "
              "%.3e (tolerance 1e-8)" % (c["runout_final"], a["runout_final"],
                                         d))
        if d > 1e-8 or a["n_steps"] != c["n_steps"]:
            fail("resuming after SIGTERM changed the run")
        return 0

    fail("unknown mode " + mode)


if __name__ == "__main__":
    sys.exit(main())
