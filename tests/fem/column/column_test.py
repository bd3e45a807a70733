#!/usr/bin/python3
"""Validation tests of the two-phase column collapse (tests/fem/column).

    column_test.py run     EXE BASE.prm OUT [--np N] [--set SECTION/ENTRY=VALUE]...
    column_test.py stable  OUT TOLERANCE [--early T]
    column_test.py dry     OUT LOW HIGH
    column_test.py cohesive OUT ANGLE_TOLERANCE DEFORMATION_TOLERANCE AREA_TOLERANCE
    column_test.py compare OUT_A OUT_B TOLERANCE
    column_test.py restart EXE BASE.prm OUT [--set ...]
    column_test.py resume_checks EXE BASE.prm OUT [--set ...]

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
import re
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


def check_series_continues(out, label):
    """No duplicated or missing rows in time_series.csv and nonlinear.csv
    after a resume from a checkpoint older than the kill: the steps of the
    series are 0, 1, ..., n (nonlinear.csv: 1 ... n, each with its
    iterations in order)."""
    steps = [int(r["step"]) for r in series(out)]
    if steps != list(range(len(steps))):
        fail("%s: time_series.csv steps are not 0..%d in order (%d rows, "
             "%d distinct)" % (label, len(steps) - 1, len(steps),
                               len(set(steps))))
    with open(os.path.join(out, "nonlinear.csv")) as f:
        rows = [(int(float(r["step"])), int(float(r["iteration"])))
                for r in csv.DictReader(f)]
    if rows != sorted(set(rows)) or sorted({k for k, _ in rows}) != steps[1:]:
        fail("%s: nonlinear.csv has duplicated or missing steps" % label)
    print("%s: %d steps in the series, none twice" % (label, len(steps)))


def run_expect(command_line, code, pattern, out):
    """Run, expect exit code `code` and standard error matching `pattern`;
    a refused resume writes no summary.json."""
    r = subprocess.run(command_line, capture_output=True, text=True)
    print("exit %d: %s" % (r.returncode, r.stderr.strip()[-600:]))
    if r.returncode != code:
        fail("exit code %d, expected %d" % (r.returncode, code))
    if pattern and not re.search(pattern, r.stderr):
        fail("the message does not match %r" % pattern)
    if code != 0 and os.path.exists(os.path.join(out, "summary.json")):
        fail("a refused run wrote summary.json")


def kill_after_checkpoint(exe, prm, out, np):
    """Run until a checkpoint exists and some steps after it, then SIGKILL:
    the output directory holds a checkpoint older than its series."""
    p = subprocess.Popen(command(exe, prm, np))
    last = os.path.join(out, "checkpoint", "last")
    t0 = time.time()
    while not os.path.exists(last) and p.poll() is None:
        time.sleep(0.05)
        if time.time() - t0 > 300:
            p.kill()
            fail("no checkpoint written")
    csvfile = os.path.join(out, "time_series.csv")

    def lines():
        with open(csvfile) as f:
            return len(f.readlines())
    rows = lines()
    while p.poll() is None and lines() < rows + 3:
        time.sleep(0.05)
    if p.poll() is not None:
        fail("the run ended before it could be killed")
    p.send_signal(signal.SIGKILL)
    p.wait()


def damaged_copy(out, name, damage):
    """A copy of the output directory with its checkpoint damaged."""
    copy = out + "_" + name
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(out, copy)
    slot = open(os.path.join(copy, "checkpoint", "last")).read().strip()
    damage(os.path.join(copy, "checkpoint", slot))
    prm = os.path.join(copy, "test.prm")
    with open(prm) as f:
        text = f.read()
    with open(prm, "w") as f:
        f.write(override(text, [("Output/Directory", copy)]))
    return copy, prm


def flip_mesh_byte(slot):
    path = os.path.join(slot, "mesh_fixed.data")
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2] ^= 0x5A
    open(path, "wb").write(bytes(data))


def truncate_record(slot):
    path = os.path.join(slot, "state.bin")
    data = open(path, "rb").read()
    open(path, "wb").write(data[: len(data) // 2])


def resume_checks(args):
    """A checkpoint is resumed only by the input that wrote it and only
    when it is intact: a changed entry is refused (exit 2, the entry with
    both values), unless Checkpoint/Allow changed entries lists it; a
    checkpoint with a flipped byte or a truncated record is refused (exit
    2); the resumed run's series has no duplicated rows."""
    settings, rest, np = parse_sets(args)
    exe, base, out = rest
    shutil.rmtree(out, ignore_errors=True)
    prm = write_prm(base, out, settings)
    kill_after_checkpoint(exe, prm, out, np)

    for name, damage, pattern in (
            ("flipped", flip_mesh_byte,
             r"mesh_fixed.data is corrupt: its data do not match"),
            ("truncated", truncate_record, r"state.bin' is truncated")):
        copy, copy_prm = damaged_copy(out, name, damage)
        run_expect(command(exe, copy_prm, np), 2, pattern, copy)

    entry = "Material model/mu(I)/Cohesive length over H0"
    changed = write_prm(base, out, settings + [(entry, "0.3")])
    run_expect(command(exe, changed, np), 2,
               re.escape(entry) + r" = 0\.1 there, 0\.3 here", out)
    allowed = write_prm(base, out, settings + [
        (entry, "0.3"),
        ("Checkpoint/Allow changed entries", "Cohesive length over H0")])
    run_expect(command(exe, allowed, np), 0, None, out)
    if not summary(out)["resumed"]:
        fail("the allowed change did not resume")
    check_series_continues(out, "resumed after SIGKILL")
    return 0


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

    if mode == "collapse_stop":
        # 'Stop when collapsed': the run ends at the step whose displacement
        # first exceeds the threshold D_c, so D_c < D <= D_c + (the largest
        # velocity of the run) x (the largest step) / H0, the most one step
        # can add.
        out, threshold = args[0], float(args[1])
        s, rows = summary(out), series(out)
        H0 = s["height_initial"]
        step_bound = (max(r["max_velocity"] for r in rows)
                      * max(r["dt"] for r in rows) / H0)
        D = s["max_displacement"] / H0
        print("stop when collapsed: stop '%s' at t = %.4g, verdict %s, "
              "displacement %.4f H0 in (%g, %.4f]"
              % (s["stop_reason"], s["t_end"], s["verdict"], D, threshold,
                 threshold + step_bound))
        if s["verdict"] != "collapse" or s["stop_reason"] != "collapse verdict":
            fail("not stopped at the collapse verdict")
        if not threshold < D <= threshold + step_bound:
            fail("not stopped at the first step past the threshold")
        return 0

    if mode == "converged":
        # Every step of the run met its nonlinear tolerance (the solver's
        # own criterion, |R| <= 1e-2 max(|R_0|, |L|), the entry's value).
        s = summary(args[0])
        print("%s: %d steps, %d not converged, %.2f linearisations a step"
              % (args[0], s["n_steps"], s["steps_not_converged"],
                 s["nonlinear_iterations"] / max(s["n_steps"], 1)))
        if s["steps_not_converged"] != 0:
            fail("%d steps did not converge" % s["steps_not_converged"])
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
        state = os.path.join(killed, "checkpoint", "b", "state.bin")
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
        check_series_continues(killed, "SIGKILL + resume")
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

    if mode == "resume_checks":
        return resume_checks(args)

    fail("unknown mode " + mode)


if __name__ == "__main__":
    sys.exit(main())
