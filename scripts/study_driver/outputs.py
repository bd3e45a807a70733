"""What a study writes into its output directory: results.csv (one row per
run), thresholds.csv (a bisection's brackets), study.json (the totals, the
engine, the executable) and the figures of Study/Figures. Every file is
written atomically (a temporary file renamed), so an interrupted write
never leaves half a table."""
import csv
import json
import os


def write_csv(path, rows):
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    os.replace(path + ".tmp", path)


def remove(path):
    try:
        os.remove(path)
    except FileNotFoundError:
        pass


def write_json(path, data):
    with open(path + ".tmp", "w") as f:
        json.dump(data, f, indent=2)
    os.replace(path + ".tmp", path)


def write_figures(study, rows, thresholds, say):
    if not study.figures:
        return
    import slump_figures
    for fig in study.figures:
        out = slump_figures.make(fig, study.output, rows, thresholds)
        say(f"figure {fig}: {out}")
