"""Reading the timing harness's CSVs and summarising them (standard library only).

A CSV from `timing` starts with "# key: value" context lines (cpu, cores,
compiler, build_type, commit, date, command), then a header, then one row per
measured run. Everything the plots and the write-up say comes from here.
"""

import csv
import math
import os
import statistics

NUMERIC = {
    "width", "height", "lights", "density", "obstacle_fraction", "strength", "threads", "column_chunk", "rep",
    "seconds",
    "pixels_per_second", "differing_fraction", "threads_started", "pairs_considered", "obstacle_pixels",
    "culled_by_radius", "saturated", "adjacent", "clear_boxes", "map_decided", "walks", "steps", "shadowed",
    "map_cells",
    "prepare_seconds", "light_seconds", "shade_seconds", "elements", "sum", "expected",
}


class Table:
    """One CSV: its context lines and its rows (dicts, numbers converted)."""

    def __init__(self, path):
        self.path = path
        self.context = {}
        lines = []
        with open(path, newline="") as f:
            for line in f:
                if line.startswith("# ") and not lines:
                    key, _, value = line[2:].rstrip("\n").partition(": ")
                    self.context[key] = value
                else:
                    lines.append(line)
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


def engine_rows(table, engine, column_chunk=0.0, **conditions):
    """The library's course-exact rows of one engine; for the columns engine only
    those with the given chunking (0: one block per thread, as before the option
    existed, so CSVs without the column count as 0)."""
    rows = table.select(renderer="course", engine=engine, **conditions)
    return [r for r in rows if (r.get("column_chunk") or 0.0) == column_chunk]


def column_chunks(table):
    """The columns engine's chunk sizes measured in a table, > 0 only."""
    return sorted({r.get("column_chunk") or 0.0 for r in table.rows if r["engine"] == "columns"} - {0.0})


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
