"""Reading the timing harness's CSVs and summarising them (standard library only).

A CSV from `timing` starts with "# key: value" context lines (cpu, cores,
compiler, build_type, commit, date, command), then a header, then one row per
measured run. The accuracy study's CSV (`timing --accuracy`) has the same context
lines, then one row per mode and scene (class Accuracy).
Everything the plots and the write-up say comes from here.
"""

import csv
import math
import os
import re
import statistics

NUMERIC = {
    "width", "height", "lights", "density", "obstacle_fraction", "strength", "threads", "column_chunk", "rep",
    "seconds",
    "pixels_per_second", "differing_fraction", "threads_started", "pairs_considered", "obstacle_pixels",
    "culled_by_radius", "saturated", "adjacent", "clear_boxes", "lit", "walks", "steps", "shadowed",
    "sweep_steps", "sweep_windows", "sweep_runs", "sweep_cells", "sweep_clear_quadrants",
    "prepare_seconds", "light_seconds", "shade_seconds", "elements", "sum", "expected",
}


def read_context(path):
    """The context lines of a CSV written by timing ("# key: value", before the
    header) as a dict, and the lines after them."""
    context = {}
    lines = []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("# ") and not lines:
                key, _, value = line[2:].rstrip("\n").partition(": ")
                context[key] = value
            else:
                lines.append(line)
    return context, lines


class Table:
    """One CSV: its context lines and its rows (dicts, numbers converted)."""

    def __init__(self, path):
        self.path = path
        self.context, lines = read_context(path)
        self.rows = []
        for raw in csv.DictReader(lines):
            row = {}
            for key, value in raw.items():
                if key in NUMERIC and value != "":
                    row[key] = float(value)
                else:
                    row[key] = value
            self.rows.append(row)
        if not self.rows:
            raise ValueError(f"{path}: no data rows")

    def select(self, **conditions):
        """Rows whose fields equal every given value."""
        return [r for r in self.rows if all(r.get(k) == v for k, v in conditions.items())]


def load(directory):
    """Every known CSV of a study folder, by name (threads, size, ...)."""
    tables = {}
    for name in ("threads", "size", "lights", "density", "cluster", "peers", "peers42", "sum"):
        path = os.path.join(directory, name + ".csv")
        if os.path.exists(path):
            tables[name] = Table(path)
    return tables


class Stat:
    """Median, minimum and maximum of repeated measurements."""

    def __init__(self, values):
        if not values:
            raise ValueError("no measurements")
        self.values = sorted(values)
        self.median = statistics.median(self.values)
        self.min = self.values[0]
        self.max = self.values[-1]
        self.n = len(self.values)


def series(rows, x_key, value="seconds"):
    """[(x, Stat)] sorted by x, grouping rows by x_key."""
    groups = {}
    for r in rows:
        groups.setdefault(r[x_key], []).append(r[value])
    return [(x, Stat(v)) for x, v in sorted(groups.items())]


def stat(rows, value="seconds"):
    return Stat([r[value] for r in rows])


def chunk_of(row):
    """A row's column chunk (0: one block per thread; CSVs from before the option
    existed have no such column and count as 0)."""
    return row.get("column_chunk") or 0.0


def default_chunk(table):
    """The chunking of the columns engine in a sweep that measured one (the harness's
    default, which follows the library's); where several were measured, the smallest."""
    chunks = sorted({chunk_of(r) for r in table.rows if r["engine"] == "columns"})
    return chunks[0] if chunks else 0.0


def engine_rows(table, engine, column_chunk=None, **conditions):
    """The library's course-exact rows of one engine; for the columns engine only
    those with the given chunking (None: the table's default_chunk)."""
    rows = table.select(renderer="course", engine=engine, **conditions)
    if engine != "columns":
        return rows
    if column_chunk is None:
        column_chunk = default_chunk(table)
    return [r for r in rows if chunk_of(r) == column_chunk]


def column_chunks(table):
    """The columns engine's chunk sizes measured in a table (0 included)."""
    return sorted({chunk_of(r) for r in table.rows if r["engine"] == "columns"})


def chunk_text(chunk):
    """How the columns engine split the columns at this chunk size."""
    return "one contiguous block per thread" if chunk == 0 else f"chunks of {int(chunk)} columns"


def loglog_slope(points):
    """Least-squares slope of log(y) against log(x) over (x, y) pairs."""
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx = sum(xs) / len(xs)
    my = sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        raise ValueError("need two distinct x values")
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def machine_line(context):
    """The machine and the build, for captions."""
    return (f"{context.get('cpu', 'unknown CPU')}, {context.get('cores', '?')} cores; "
            f"{context.get('compiler', '?')} {context.get('build_type', '?')}; "
            f"commit {context.get('commit', 'unknown')}; {context.get('date', '?')}; "
            f"load average {context.get('load', '?').split(' ')[0]} at the start")


# ---------------------------------------------------------------- the accuracy study

ACCURACY_COLUMNS = ("mode", "scene", "seconds", "mean_abs_error", "max_abs_error", "pct_pixels_off_by_more_than_2",
                    "psnr")
# The ground truth's convergence checks, not modes: 16 x 16 samples against analytic
# coverage (point lights), or 12 x 12 against 16 x 16 samples (area lights).
TRUTH_CHECKS = ("truth-check16", "truth-check12")


def pareto(points):
    """Names of the points {name: (time, error)} that no other point dominates (<= on both
    axes, < on one), sorted by time."""
    front = []
    for name, (t, e) in points.items():
        dominated = any(
            (t2 <= t and e2 <= e) and (t2 < t or e2 < e) for n2, (t2, e2) in points.items() if n2 != name
        )
        if not dominated:
            front.append(name)
    return sorted(front, key=lambda n: points[n][0])


class Accuracy:
    """The CSV of `timing --accuracy`: the context lines (a "study" line among them:
    seed, reps, ground truth), then one row per (mode, scene).

    modes and scenes keep the CSV's order; cell(mode, scene, column) is one number;
    points[mode] = (seconds summed over the scenes, mean_abs_error averaged over them);
    front = the Pareto front of points; truth_check = the convergence rows by scene, each
    with "check" = N of its N x N render.
    Raises ValueError when the file is not such a CSV."""

    def __init__(self, path):
        self.path = path
        self.context, lines = read_context(path)
        reader = csv.DictReader(lines)
        missing = [c for c in ("mode", "scene", "seconds", "mean_abs_error") if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: not an accuracy CSV (missing columns {', '.join(missing)})")
        self.cells = {}
        self.modes, self.scenes = [], []
        self.truth_check = {}
        for raw in reader:
            row = {k: (float(v) if k in ACCURACY_COLUMNS[2:] and v not in ("", None) else v) for k, v in raw.items()}
            if row["mode"] in TRUTH_CHECKS:
                row["check"] = int(row["mode"][len("truth-check"):])
                self.truth_check[row["scene"]] = row
                continue
            if row["mode"] not in self.modes:
                self.modes.append(row["mode"])
            if row["scene"] not in self.scenes:
                self.scenes.append(row["scene"])
            self.cells[(row["mode"], row["scene"])] = row
        if not self.cells:
            raise ValueError(f"{path}: no data rows")
        for m in self.modes:
            for s in self.scenes:
                if (m, s) not in self.cells:
                    raise ValueError(f"{path}: no row for mode {m} on scene {s}")
        self.points = {m: (sum(self.cell(m, s, "seconds") for s in self.scenes),
                           sum(self.cell(m, s, "mean_abs_error") for s in self.scenes) / len(self.scenes))
                       for m in self.modes}
        self.front = pareto(self.points)
        study = self.context.get("study", "")
        found = re.search(r"seed (\d+)", study)
        self.seed = int(found.group(1)) if found else None
        found = re.search(r"(\d+) reps", study)
        self.reps = int(found.group(1)) if found else None
        found = re.search(r"ground truth ([^;]*)", study)
        self.truth = found.group(1).strip() if found else None

    def cell(self, mode, scene, column="mean_abs_error"):
        return self.cells[(mode, scene)][column]

    def seconds(self, mode):
        return self.points[mode][0]

    def error(self, mode):
        return self.points[mode][1]


def load_accuracy(directory):
    """The accuracy study of a study folder (accuracy.csv), or None when it was not run."""
    path = os.path.join(directory, "accuracy.csv")
    return Accuracy(path) if os.path.exists(path) else None
