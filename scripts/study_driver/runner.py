"""One invocation of a study: lock it, sort its cases into finished (the
same input ran to the end: reused) and to run, check those with the
solver's --validate, run them on the engine (grid: all at once; bisection:
one round of each threshold at a time), and write the outputs. Ctrl-C (or
SIGTERM) stops it: queued cases never start, running ones checkpoint and
exit 4, what is done is written, and the next invocation resumes."""
import collections
import sys
import time

from . import bisection, case_record, cases, launch, outputs, validation
from .engine import Engine, local_cores
from .errors import StudyInterrupted
from .lock import StudyLock
from .progress import Progress

STOP_GRACE_S = 600.0   # how long a stopped study waits for its checkpoints


def local_concurrency(study):
    """Cases at a time on this machine: --jobs, or one per `Cores per
    case` of the cores this process may use."""
    return study.jobs or max(1, local_cores() // study.cores_per_case)


class StudyRun:
    def __init__(self, study, scheduler=None, scheduler_file=None,
                 stream=sys.stdout):
        self.study = study
        self.scheduler, self.scheduler_file = scheduler, scheduler_file
        self.engine = None
        self.rows = {}            # order key -> row
        self.thresholds = []
        self.interrupted = False
        self.t0 = time.time()
        # seconds spent validating and starting the engine, and the span
        # from the first case submitted to the last one ended
        self.timings = dict(validation_s=0., engine_start_s=0.)
        self.first_submit = self.last_result = None
        self.progress = Progress(study.name, 1, stream)

    # ------------------------------------------------------------- steps
    def run(self):
        with StudyLock(self.study.output):
            try:
                if self.study.mode == "grid":
                    self.run_grid()
                else:
                    self.run_bisections()
            except KeyboardInterrupt:
                self.stop()
            finally:
                if self.engine is not None:
                    self.engine.close()
            return self.write_outputs()

    def run_grid(self):
        todo = self.sort_out([(i, cases.Case(self.study, c)) for i, c in
                              enumerate(cases.grid_cases(self.study))])
        self.validate([c for _, c in todo])
        for key, case in todo:
            self.submit(key, case)
        while self.engine is not None:
            r = self.engine.next_result()
            if r is None:
                break
            self.take(*r)

    def run_bisections(self):
        k = self.study.jobs or self.concurrency()
        self.bisections = [bisection.Bisection(c, self.study.bisection, k)
                           for c in cases.grid_cases(self.study)]
        self.rounds = {}          # bisection index -> (points, {i: row})
        for b in range(len(self.bisections)):
            self.next_round(b)
        while self.engine is not None and self.rounds:
            r = self.engine.next_result()
            if r is None:
                break
            (key, case), row = r
            self.take((key, case), row)
            self.round_row(key, row)
        self.thresholds = [b.result() for b in self.bisections]
        for t in self.thresholds:
            if "error" in t:
                self.progress.say(f"threshold not found: {t['error']}")
            else:
                self.progress.say(f"threshold of {t['parameter']}: "
                                  f"{t['threshold']:.5g} +- "
                                  f"{t['uncertainty']:.2g}")

    # --------------------------------------------------------- bisection
    def next_round(self, b):
        """Submit the next round of bisection b (its finished cases are
        taken at once), or retire it."""
        while True:
            bis = self.bisections[b]
            points = bis.points()
            self.plan_progress()
            if not points:
                self.rounds.pop(b, None)
                return
            keyed = [((b, bis.rounds, i), cases.Case(self.study, bis.case(p)))
                     for i, p in enumerate(points)]
            self.rounds[b] = (points, {})
            todo = self.sort_out(keyed)
            for key, _ in keyed:
                if key in self.rows:
                    self.rounds[b][1][key[2]] = self.rows[key]
            self.validate([c for _, c in todo])
            for key, case in todo:
                self.submit(key, case)
            if todo:
                self.plan_progress()
                return
            bis.record(points, [self.rows[key] for key, _ in keyed])

    def round_row(self, key, row):
        b, _, i = key
        points, got = self.rounds[b]
        got[i] = row
        if len(got) == len(points):
            self.bisections[b].record(points, [got[j] for j in
                                               range(len(points))])
            self.next_round(b)

    def plan_progress(self):
        self.progress.planned(sum(
            bis.rounds_left() - (1 if b in self.rounds else 0)
            for b, bis in enumerate(self.bisections)) * self.bisections[0].k
            if self.bisections else 0)

    # -------------------------------------------------------------- cases
    def sort_out(self, keyed):
        """Take the finished cases among keyed [(order key, Case)]; return
        the others, saying why each group is run again."""
        todo, why = [], collections.Counter()
        for key, case in keyed:
            summary = case_record.finished_summary(case.directory,
                                                   case.fingerprint)
            if summary is not None:
                row = dict(case.overrides, **summary)
                row.update(status="reused", case_dir=case.directory)
                self.progress.reused_now(1)
                self.rows[key] = row
                self.print_case(row, case)
                continue
            todo.append((key, case))
            if case_record.holds_other_input(case.directory, case.fingerprint):
                why[self.change_reason(case)] += 1
        for reason, n in why.items():
            self.progress.say(f"{n} case{'s' if n > 1 else ''} run again: "
                              f"{reason}")
        return todo

    @staticmethod
    def change_reason(case):
        record = case_record.read(case.directory)
        if not record:
            return "the case directory holds no record of the input it ran"
        diff = case_record.differences(
            {k: v for k, v in record.get("input", {}).items()
             if k != case.study.output_entry},
            {k: v for k, v in case.entries.items()
             if k != case.study.output_entry})
        if not diff:
            return "the executable changed"
        return "the input changed (" + "; ".join(diff) + ")"

    def validate(self, todo):
        if not todo:
            return
        engine = self.start_engine()
        t0 = time.time()
        validation.validate(self.study, todo, engine, self.progress.say)
        self.timings["validation_s"] += time.time() - t0

    def submit(self, key, case):
        engine = self.start_engine()
        if self.first_submit is None:
            self.first_submit = time.time()
        engine.submit((key, case), launch.case_spec(self.study, case))

    def take(self, tagged, row):
        key, case = tagged
        self.last_result = time.time()
        self.rows[key] = row
        self.print_case(row, case)

    def print_case(self, row, case):
        status = row.get("status")
        text = f"{status}: {case.label()}"
        if "stable" in row:
            text += f" -> stable={row['stable']}"
        if status == "ran" and isinstance(row.get("wall_time_s"),
                                          (int, float)):
            text += f" ({row['wall_time_s']:.1f} s)"
        if status in ("failed", "interrupted"):
            text += f" (exit {row.get('exit_code')}): {row.get('error', '')}"
        if self.engine is not None:
            text += " | " + self.engine.status_line()
        self.progress.say(text)

    # ------------------------------------------------------------- engine
    def concurrency(self):
        if self.scheduler or self.scheduler_file:
            return self.start_engine().capacity
        return local_concurrency(self.study)

    def start_engine(self):
        if self.engine is None:
            t0 = time.time()
            self.engine = Engine(self.study, self.progress, self.scheduler,
                                 self.scheduler_file)
            self.timings["engine_start_s"] = time.time() - t0
            self.progress.concurrency = (min(self.study.jobs,
                                             self.engine.capacity)
                                         if self.study.jobs
                                         else self.engine.capacity)
            self.progress.say(f"running on {self.engine.description}")
        return self.engine

    def stop(self):
        self.interrupted = True
        self.progress.say("interrupted: stopping the study")
        if self.engine is None:
            return
        try:
            for tagged, row in self.engine.stop(STOP_GRACE_S):
                self.take(tagged, row)
        except KeyboardInterrupt:
            self.progress.say("interrupted again: not waiting for the "
                              "running cases (they still checkpoint)")

    # ------------------------------------------------------------ outputs
    def write_outputs(self):
        s = self.study
        rows = [self.rows[k] for k in sorted(self.rows)]
        outputs.write_csv(f"{s.output}/results.csv", rows)
        if s.mode == "bisection":
            if self.interrupted:   # no earlier brackets beside these rows
                outputs.remove(f"{s.output}/thresholds.csv")
            else:
                outputs.write_csv(f"{s.output}/thresholds.csv",
                                  self.thresholds)
        count = collections.Counter(r.get("status") for r in rows)
        failed = count["failed"] + sum("error" in t for t in self.thresholds)
        wall = time.time() - self.t0
        engine = self.engine.description if self.engine else "no engine"
        outputs.write_json(f"{s.output}/study.json", dict(
            study=s.name, n_runs=len(rows), n_ran=count["ran"],
            n_reused=count["reused"], n_failed=count["failed"],
            n_interrupted=count["interrupted"] + count["not run"],
            interrupted=self.interrupted, wall_time_s=wall, jobs=s.jobs,
            cores_per_case=s.cores_per_case, engine=engine,
            timings=dict(self.timings, cases_s=(
                self.last_result - self.first_submit
                if self.first_submit and self.last_result else 0.)),
            executable=s.executable.identity(), thresholds=self.thresholds))
        self.progress.say(
            f"{len(rows)} runs ({count['ran']} ran, {count['reused']} reused, "
            f"{count['failed']} failed) in {wall:.1f} s on {engine}; results "
            f"in {s.output}/results.csv")
        if self.interrupted:
            raise StudyInterrupted(
                "interrupted: finished cases are kept, the running ones "
                "checkpointed; run the study again to resume")
        outputs.write_figures(s, rows, self.thresholds, self.progress.say)
        return 1 if failed else 0
