"""Plots and the write-up of a timing study.

usage: /usr/bin/python3 tools/plot_study.py --csv-dir DIR [--out DIR] [--no-pdf]

Reads the CSVs tools/study wrote (threads, size, lights, density, cluster,
peers, peers42, sum, accuracy; any may be missing, but one timing CSV is needed)
and writes:
  time_vs_threads.png, time_vs_size.png, time_vs_lights.png, time_vs_density.png
      the three required plots (and density), each overlaying the three engines:
      median with the min-max spread of the repetitions;
  speedup.png     speedup and parallel efficiency against threads;
  cluster.png     spread against clustered lights (load balance);
  peers.png       the course renderer against the naive walk and libtcod;
  sum_lab.png     Task 0, the pthread array sum;
  convergence.png N x N samples' error against analytic coverage, with 1/N (point-light scenes);
  accuracy.png    the accuracy study: time against error per mode, the Pareto front
      (the drawing tools/plot_accuracy makes);
  summary.md      the peers and accuracy tables and the findings, as markdown for the README;
  raycast_writeup.pdf  three pages: Implementation, Experimental setup, Results,
      Analysis, the accuracy study included (or said not to have been run when
      accuracy.csv is absent), typeset with ReportLab's Platypus. Every number in
      its text is computed here from the CSVs.
Run it with Debian's python (/usr/bin/python3), which sees python3-matplotlib and
python3-reportlab.
"""

import argparse
import io
import os
import re
import statistics
import sys
import textwrap
from xml.sax.saxutils import escape

import study_data as sd

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot_study: matplotlib is missing: install the Debian package python3-matplotlib "
                     "(sudo apt-get install python3-matplotlib) and run this with /usr/bin/python3\n")
    sys.exit(2)
try:
    from reportlab.lib import colors
    from reportlab.lib.pagesizes import A4
    from reportlab.lib.styles import ParagraphStyle, getSampleStyleSheet
    from reportlab.lib.units import cm, inch
    from reportlab.platypus import (Image, KeepInFrame, PageBreak, Paragraph, SimpleDocTemplate, Spacer, Table,
                                    TableStyle)
except ImportError:
    sys.stderr.write("plot_study: reportlab is missing: install the Debian package python3-reportlab "
                     "(sudo apt-get install python3-reportlab) and run this with /usr/bin/python3\n")
    sys.exit(2)

ENGINES = ("sequential", "lights", "columns")
COLOURS = {"sequential": "#333333", "lights": "#d95f02", "columns": "#1b9e77", "naive": "#7570b3",
           "libtcod": "#e7298a"}
LABELS = {"sequential": "sequential", "lights": "light-parallel", "columns": "column-parallel",
          "naive": "naive walk (prune off)", "libtcod": "libtcod FOV_SHADOW"}


def fmt_s(seconds):
    """A duration with a sensible unit."""
    if seconds >= 1:
        return f"{seconds:.2f} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.1f} ms"
    return f"{seconds * 1e6:.0f} us"


def fmt_strength(strength):
    """42 -> "42", 100000 -> "1e5"."""
    return f"{strength:.3g}".replace("e+0", "e").replace("e+", "e")


def threads_text(n):
    return "1 thread" if int(n) == 1 else f"{int(n)} threads"


def fmt_x(ratio):
    return f"{ratio:.2f}x" if ratio < 10 else f"{ratio:.0f}x"


def describe_config(table):
    r = table.rows[0]
    return (f"{int(r['width'])}x{int(r['height'])}, {int(r['lights'])} lights, density {r['density']:g}, "
            f"strength {r['strength']:g}")


# ---------------------------------------------------------------- drawing


def band(ax, xs, stats, colour, label, marker="o", linestyle="-"):
    med = [s.median for s in stats]
    ax.plot(xs, med, marker=marker, linestyle=linestyle, color=colour, label=label, markersize=4)
    ax.fill_between(xs, [s.min for s in stats], [s.max for s in stats], color=colour, alpha=0.18, linewidth=0)


def flat(ax, xs, s, colour, label, linestyle="--"):
    ax.plot([xs[0], xs[-1]], [s.median] * 2, linestyle=linestyle, color=colour, label=label)
    ax.fill_between([xs[0], xs[-1]], [s.min] * 2, [s.max] * 2, color=colour, alpha=0.12, linewidth=0)


def draw_threads(ax, t):
    xs_all = sorted({r["threads"] for r in t.rows if r["engine"] != "sequential"})
    seq = sd.stat(sd.engine_rows(t, "sequential"))
    flat(ax, xs_all, seq, COLOURS["sequential"], "sequential (1 thread)")
    for e in ("lights", "columns"):
        pts = sd.series(sd.engine_rows(t, e), "threads")
        band(ax, [x for x, _ in pts], [s for _, s in pts], COLOURS[e], LABELS[e])
    naive = t.select(renderer="naive")
    if naive:
        flat(ax, xs_all, sd.stat(naive), COLOURS["naive"], "naive walk (1 thread)", linestyle=":")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xticks(xs_all)
    ax.set_xticklabels([f"{int(x)}" for x in xs_all])
    ax.set_xlabel("threads")
    ax.set_ylabel("render time (s, log)")
    ax.set_title(f"Time against threads ({describe_config(t)})", fontsize=9)


def draw_engines_against(ax, t, key, xlabel, title, logx=True):
    for e in ENGINES:
        pts = sd.series(sd.engine_rows(t, e), key)
        if pts:
            band(ax, [x for x, _ in pts], [s for _, s in pts], COLOURS[e], LABELS[e])
    if logx:
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("render time (s, log)")
    ax.set_title(title, fontsize=9)


def draw_size(ax, t):
    for r in t.rows:
        r["pixels"] = r["width"] * r["height"]
    draw_engines_against(ax, t, "pixels", "image size (pixels, log)", "")
    sizes = sorted({(int(r["width"]), int(r["height"])) for r in t.rows})
    ax.set_xticks([w * h for w, h in sizes])
    ax.set_xticklabels([f"{w}\u00b2" if w == h else f"{w}x{h}" for w, h in sizes], fontsize=7)
    ax.minorticks_off()
    r = t.rows[0]
    ax.set_title(f"Time against image size ({int(r['lights'])} lights, density {r['density']:g}, "
                 f"{int(max(x['threads'] for x in t.rows))} threads)", fontsize=9)


def draw_lights(ax, t):
    draw_engines_against(ax, t, "lights", "lights (log)", "")
    xs = sorted({r["lights"] for r in t.rows})
    ax.set_xscale("log", base=2)
    ax.set_xticks(xs)
    ax.set_xticklabels([f"{int(x)}" for x in xs])
    r = t.rows[0]
    ax.set_title(f"Time against light count ({int(r['width'])}x{int(r['height'])}, density {r['density']:g}, "
                 f"{int(max(x['threads'] for x in t.rows))} threads)", fontsize=9)


def draw_density(ax, t):
    draw_engines_against(ax, t, "density", "obstacle density (fraction of pixels)", "", logx=False)
    r = t.rows[0]
    ax.set_title(f"Time against obstacle density ({int(r['width'])}x{int(r['height'])}, {int(r['lights'])} "
                 f"lights, {int(max(x['threads'] for x in t.rows))} threads)", fontsize=9)


def speedups(t):
    """{engine: [(threads, speedup, efficiency)]} from medians, against the sequential median."""
    seq = sd.stat(sd.engine_rows(t, "sequential")).median
    out = {}
    for e in ("lights", "columns"):
        out[e] = [(x, seq / s.median, seq / s.median / x) for x, s in sd.series(sd.engine_rows(t, e), "threads")]
    return out


def draw_speedup(ax_s, ax_e, t, cores):
    sp = speedups(t)
    xs = sorted({x for e in sp for x, _, _ in sp[e]})
    ax_s.plot(xs, [min(x, cores) for x in xs], "k:", label=f"ideal on {cores} cores")
    ax_e.plot(xs, [min(x, cores) / x for x in xs], "k:", label=f"ideal on {cores} cores")
    for e, pts in sp.items():
        ax_s.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=COLOURS[e], label=LABELS[e], markersize=4)
        ax_e.plot([p[0] for p in pts], [p[2] for p in pts], "o-", color=COLOURS[e], label=LABELS[e], markersize=4)
    for ax in (ax_s, ax_e):
        ax.set_xscale("log", base=2)
        ax.set_xticks(xs)
        ax.set_xticklabels([f"{int(x)}" for x in xs])
        ax.set_xlabel("threads")
    ax_s.set_ylabel("speedup over sequential (median)")
    ax_e.set_ylabel("parallel efficiency (speedup / threads)")
    ax_s.set_title("Speedup", fontsize=9)
    ax_e.set_title("Parallel efficiency", fontsize=9)


def cluster_variants(t):
    """[(label, colour, rows selector)] of the load-balance figure: the sequential and
    light engines, then the columns engine with each chunking measured."""
    out = [(LABELS[e], COLOURS[e], (lambda lay, e=e: sd.engine_rows(t, e, layout=lay)))
           for e in ("sequential", "lights")]
    greens = ["#1b9e77", "#66a61e", "#a6d854", "#0b6e4f"]
    for i, chunk in enumerate(sd.column_chunks(t)):
        out.append((f"column-parallel, {'blocks' if chunk == 0 else f'chunks of {int(chunk)}'}",
                    greens[i % len(greens)],
                    (lambda lay, chunk=chunk: sd.engine_rows(t, "columns", column_chunk=chunk, layout=lay))))
    return out


def draw_cluster(ax, t):
    layouts = ["assignment", "cluster"]
    variants = cluster_variants(t)
    width = 0.8 / len(variants)
    for i, (label, colour, rows) in enumerate(variants):
        meds, los, his = [], [], []
        for lay in layouts:
            s = sd.stat(rows(lay))
            meds.append(s.median)
            los.append(s.median - s.min)
            his.append(s.max - s.median)
        offset = (i - (len(variants) - 1) / 2) * width
        ax.bar([j + offset for j in range(len(layouts))], meds, width, yerr=[los, his],
               color=colour, label=label, capsize=3)
    ax.set_xticks(range(len(layouts)))
    ax.set_xticklabels(["assignment layout (spread)", "clustered near the left edge"])
    ax.set_ylabel("render time (s)")
    r = t.rows[0]
    ax.set_title(f"Load balance: spread against clustered lights ({int(r['width'])}x{int(r['height'])}, "
                 f"{int(r['lights'])} lights, {int(max(x['threads'] for x in t.rows))} threads)", fontsize=9)


def peer_summary(tables):
    """[(scene, strength, {renderer: Stat}, libtcod differing fraction)]."""
    out = []
    for name in ("peers", "peers42"):
        t = tables.get(name)
        if not t:
            continue
        for scene in sorted({r["scene"] for r in t.rows}):
            strength = t.select(scene=scene)[0]["strength"]
            stats = {}
            diff = None
            for renderer in ("course", "naive", "libtcod"):
                rows = t.select(scene=scene, renderer=renderer, engine="sequential")
                if rows:
                    stats[renderer] = sd.stat(rows)
                    if renderer == "libtcod":
                        diff = rows[0]["differing_fraction"]
            for e in ("lights", "columns"):  # the parallel engines, where measured
                for threads in (1.0, 2.0):
                    rows = t.select(scene=scene, renderer="course", engine=e, threads=threads)
                    if rows:
                        stats[f"{e}{int(threads)}"] = sd.stat(rows)
            out.append((scene, strength, stats, diff))
    return out


def draw_peers(ax, tables):
    summary = peer_summary(tables)
    width = 0.27
    labels = []
    for j, (scene, strength, stats, _) in enumerate(summary):
        labels.append(f"{scene.replace('.png', '').replace('large_', '')}\ns={fmt_strength(strength)}")
        for i, renderer in enumerate(("course", "naive", "libtcod")):
            if renderer in stats:
                s = stats[renderer]
                colour = COLOURS["sequential" if renderer == "course" else renderer]
                label = "raycaster (course-exact, 1 thread)" if renderer == "course" else LABELS[renderer]
                ax.bar(j + (i - 1) * width, s.median, width, color=colour, label=label if j == 0 or
                       renderer not in summary[0][2] else None,
                       yerr=[[s.median - s.min], [s.max - s.median]], capsize=2)
    ax.set_yscale("log")
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, fontsize=7)
    ax.set_ylabel("render time (s, log)")
    ax.set_title("Peers on the course's 400x400 scenes, 8 lights (one thread each)", fontsize=9)


def draw_sum(ax, t):
    seq = sd.stat(t.select(mode="sequential"))
    pts = sd.series(t.select(mode="parallel"), "threads")
    xs = [x for x, _ in pts]
    flat(ax, xs, seq, COLOURS["sequential"], "sequential loop")
    band(ax, xs, [s for _, s in pts], COLOURS["columns"], "pthreads, balanced chunks")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(xs)
    ax.set_xticklabels([f"{int(x)}" for x in xs])
    ax.minorticks_off()
    ax.set_xlabel("threads")
    ax.set_ylabel("time (s, log)")
    ax.set_title(f"Task 0: summing {int(t.rows[0]['elements']):,} integers", fontsize=9)


ACCURACY_FLOOR = 1e-3  # an error of exactly 0 cannot sit on a log axis


def label_points(ax, points, fontsize):
    """Names next to points [(name, x, y)] without overlapping each other or the points: each label
    takes the first of a few places around its point that is still free (in display space)."""
    fig = ax.figure
    ax.autoscale_view()
    renderer = fig.canvas.get_renderer()
    to_px = ax.transData.transform
    dot = (fontsize * 4.5) ** 0.5 / 2 + 0.5  # a mode's marker radius (draw_accuracy's s), in points
    scale = fig.dpi / 72.0  # points to pixels
    taken = [(x - dot * scale, y - dot * scale, x + dot * scale, y + dot * scale)
             for x, y in (to_px((px, py)) for _, px, py in points)]
    places = [((4, 3), "left", "bottom"), ((4, -3), "left", "top"), ((-4, 3), "right", "bottom"),
              ((-4, -3), "right", "top"), ((0, 6), "center", "bottom"), ((0, -6), "center", "top")]
    for name, px, py in points:
        chosen = None
        for offset, ha, va in places:
            label = ax.annotate(name, (px, py), textcoords="offset points", xytext=offset, fontsize=fontsize,
                                ha=ha, va=va)
            box = label.get_window_extent(renderer)
            extent = (box.x0, box.y0, box.x1, box.y1)
            axes_box = ax.get_window_extent(renderer)
            inside = (extent[0] >= axes_box.x0 and extent[2] <= axes_box.x1 and extent[1] >= axes_box.y0
                      and extent[3] <= axes_box.y1)
            free = not any(extent[0] < b[2] and b[0] < extent[2] and extent[1] < b[3] and b[1] < extent[3]
                           for b in taken)
            if inside and free:
                chosen = extent
                break
            label.remove()
        if chosen is None:  # nowhere free: the first place anyway
            offset, ha, va = places[0]
            label = ax.annotate(name, (px, py), textcoords="offset points", xytext=offset, fontsize=fontsize,
                                ha=ha, va=va)
            box = label.get_window_extent(renderer)
            chosen = (box.x0, box.y0, box.x1, box.y1)
        taken.append(chosen)


def draw_accuracy(ax, acc, fontsize=9):
    """Time against error, one point per mode (seconds summed over the scenes, error
    averaged over them), each scene's own point faint behind it; the Pareto front in red."""
    for m in acc.modes:
        ax.scatter([acc.cell(m, s, "seconds") for s in acc.scenes],
                   [max(acc.cell(m, s), ACCURACY_FLOOR) for s in acc.scenes], s=fontsize * 1.3, alpha=0.25,
                   color="grey", linewidths=0)
    ax.plot([acc.seconds(m) for m in acc.front], [max(acc.error(m), ACCURACY_FLOOR) for m in acc.front], "-",
            color="tab:red", label="Pareto front", zorder=1)
    for m in acc.modes:
        t, e = acc.seconds(m), max(acc.error(m), ACCURACY_FLOOR)
        ax.scatter([t], [e], s=fontsize * 4.5, color="tab:red" if m in acc.front else "tab:blue", zorder=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    label_points(ax, [(m, acc.seconds(m), max(acc.error(m), ACCURACY_FLOOR)) for m in acc.modes], fontsize)
    ax.set_xlabel("render time, s (median per scene, summed over scenes; sequential engine)" if fontsize >= 8 else
                  "render time, s (per-scene medians summed; sequential)")
    ax.set_ylabel("mean abs error vs ground truth (0-255)")
    ax.set_title("What accuracy costs: time against error per mode (faint: single scenes)", fontsize=fontsize)
    ax.grid(True, which="both", alpha=0.3)


def convergence_points(acc):
    """{scene: [(N, error)]}: N x N samples against analytic coverage on the scenes whose
    truth is analytic coverage (their check is 16 x 16 samples); empty without them."""
    samples = sorted((int(m[len("samples"):]), m) for m in acc.modes
                     if m.startswith("samples") and m[len("samples"):].isdigit())
    out = {}
    for scene, check in acc.truth_check.items():
        if check["check"] != 16:
            continue
        out[scene] = [(n, acc.cell(m, scene)) for n, m in samples] + [(16, check["mean_abs_error"])]
    return out


def draw_convergence(ax, acc, fontsize=9):
    """N x N samples' mean error against analytic coverage, per point-light scene, with 1/N."""
    points = convergence_points(acc)
    for scene, pts in points.items():
        ax.plot([n for n, _ in pts], [max(e, ACCURACY_FLOOR) for _, e in pts], "o-", label=scene)
    if points:
        first = [pts[0] for pts in points.values()]
        n0 = first[0][0]
        e0 = statistics.mean(e for _, e in first)
        ns = sorted({n for pts in points.values() for n, _ in pts})
        ax.plot(ns, [e0 * n0 / n for n in ns], "k--", label="1 / N")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("N (N x N samples per pixel)")
    ax.set_ylabel("mean abs error vs analytic coverage (0-255)")
    ax.set_title("Samples converge to analytic coverage (point-light scenes)", fontsize=fontsize)
    ax.grid(True, which="both", alpha=0.3)


def finish(fig, ax, context, path, legend=True):
    if legend:
        ax.legend(fontsize=7, loc="best")
    ax.grid(True, which="major", alpha=0.3)
    caption = textwrap.fill("Machine: " + sd.machine_line(context), width=int(fig.get_figwidth() * 19))
    fig.text(0.01, 0.01, caption, fontsize=6.5, color="#555555")
    fig.tight_layout(rect=(0, 0.025 + 0.02 * caption.count("\n"), 1, 1))
    fig.savefig(path, dpi=130)
    plt.close(fig)


def write_pngs(tables, out, acc=None):
    written = []

    def single(name, draw, table, **kw):
        fig, ax = plt.subplots(figsize=(7, 4.3))
        draw(ax, table, **kw)
        path = os.path.join(out, name)
        finish(fig, ax, table.context, path)
        written.append(path)

    if "threads" in tables:
        single("time_vs_threads.png", draw_threads, tables["threads"])
        fig, (a, b) = plt.subplots(1, 2, figsize=(9, 4))
        draw_speedup(a, b, tables["threads"], int(tables["threads"].context.get("cores", "1")))
        a.legend(fontsize=7)
        a.grid(True, alpha=0.3)
        path = os.path.join(out, "speedup.png")
        finish(fig, b, tables["threads"].context, path)
        written.append(path)
    if "size" in tables:
        single("time_vs_size.png", draw_size, tables["size"])
    if "lights" in tables:
        single("time_vs_lights.png", draw_lights, tables["lights"])
    if "density" in tables:
        single("time_vs_density.png", draw_density, tables["density"])
    if "cluster" in tables:
        single("cluster.png", draw_cluster, tables["cluster"])
    if "peers" in tables:
        fig, ax = plt.subplots(figsize=(8, 4.3))
        draw_peers(ax, tables)
        path = os.path.join(out, "peers.png")
        finish(fig, ax, tables["peers"].context, path)
        written.append(path)
    if "sum" in tables:
        single("sum_lab.png", draw_sum, tables["sum"])
    if acc is not None:
        fig, ax = plt.subplots(figsize=(8, 5.5))
        draw_accuracy(ax, acc)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(out, "accuracy.png")
        fig.savefig(path, dpi=130)
        plt.close(fig)
        written.append(path)
        if convergence_points(acc):
            single("convergence.png", draw_convergence, acc)
    return written


# ---------------------------------------------------------------- findings


def findings(tables):
    """Every number the write-up quotes, computed from the CSVs, as sentences."""
    f = {"results": [], "analysis": [], "setup": []}
    R, A = f["results"], f["analysis"]
    cores = 1
    if "threads" in tables:
        t = tables["threads"]
        cores = int(t.context.get("cores", "1"))
        seq = sd.stat(sd.engine_rows(t, "sequential"))
        sp = speedups(t)
        one = {e: sd.stat(sd.engine_rows(t, e, threads=1.0)).median for e in ("lights", "columns")}
        phases = {k: sd.stat(sd.engine_rows(t, "sequential"), k).median
                  for k in ("prepare_seconds", "light_seconds", "shade_seconds")}
        R.append(f"Threads ({describe_config(t)}): sequential median {fmt_s(seq.median)} "
                 f"(min {fmt_s(seq.min)}, max {fmt_s(seq.max)}, {seq.n} runs); its phases: preparing "
                 f"{fmt_s(phases['prepare_seconds'])}, lighting {fmt_s(phases['light_seconds'])}, shading "
                 f"{fmt_s(phases['shade_seconds'])} (medians).")
        for e in ("lights", "columns"):
            best = max(sp[e], key=lambda p: p[1])
            at2 = [p for p in sp[e] if p[0] == 2]
            text = f"{LABELS[e].capitalize()}: best speedup {fmt_x(best[1])} at {int(best[0])} threads"
            if at2:
                text += f"; at 2 threads {fmt_x(at2[0][1])}, efficiency {at2[0][2] * 100:.0f}%"
            R.append(text + ".")
        ratios = [one["lights"] / seq.median, one["columns"] / seq.median]
        verdict = ("Both above 1: that is the cost of starting and joining a pthread and, for the light engine, "
                   "of taking a band's lock per band." if min(ratios) > 1.0 else
                   "A ratio below 1 cannot come from doing more work; it measures the run-to-run noise of a "
                   "shared machine, which is larger than the threading overhead here." if min(ratios) < 0.95 else
                   "The overhead of one pthread and its bookkeeping is within the noise.")
        A.append("Thread overhead. With one thread the parallel engines run the same kernel plus their "
                 f"scaffolding: the light engine takes {ratios[0]:.2f} and the column engine "
                 f"{ratios[1]:.2f} times the sequential median. " + verdict)
        top = max(r["threads"] for r in t.rows)
        if top > cores:
            changes = []
            for e in ("lights", "columns"):
                at_cores = sd.engine_rows(t, e, threads=float(cores))
                at_top = sd.engine_rows(t, e, threads=top)
                if at_cores and at_top:
                    ratio = sd.stat(at_top).median / sd.stat(at_cores).median
                    changes.append(f"{LABELS[e]} {ratio:.2f}x the time" +
                                   (" (slower)" if ratio > 1.02 else " (faster)" if ratio < 0.98 else " (no change)"))
            started = max(r["threads_started"] for r in sd.engine_rows(t, "lights", threads=top))
            lights_n = int(t.rows[0]["lights"])
            A.append(f"Two cores, then oversubscription. This machine has {cores} cores. Going from {cores} to "
                     f"{int(top)} threads gives " + "; ".join(changes) + ". Threads beyond the cores can only "
                     "time-share them, adding start-up, context switches and cache contention; the light engine "
                     f"cannot oversubscribe beyond its lights: at {int(top)} threads it started {int(started)} "
                     f"({lights_n} lights).")
        best_all = max(p[1] for e in sp for p in sp[e])
        if best_all > cores * 1.05:
            A.append(f"Caution: the best measured speedup, {fmt_x(best_all)}, exceeds the {cores} cores, which "
                     "parallelism alone cannot do. The machine was shared with other work while it was measured "
                     f"(load averages at the start: {t.context.get('load', 'not recorded')}), and a process with "
                     "more runnable threads wins a larger share of shared cores, so the ratios above overstate "
                     "what the engines gain on an idle machine; the sequential baseline suffered the same load.")
    if "size" in tables:
        t = tables["size"]
        for r in t.rows:
            r["pixels"] = r["width"] * r["height"]
        pts = [(x, s.median) for x, s in sd.series(sd.engine_rows(t, "sequential"), "pixels")]
        big = [p for p in pts if p[0] >= 64 * 64] or pts
        if len(big) >= 2:
            k = sd.loglog_slope(big)
            R.append(f"Image size: the sequential time grows as pixels^{k:.2f} from {int(big[0][0]**0.5)}^2 to "
                     f"{int(big[-1][0]**0.5)}^2 pixels (least-squares slope on log-log axes; "
                     f"{fmt_s(big[0][1])} to {fmt_s(big[-1][1])}).")
            growth = ("grows with the image" if k > 1.1 else "stays about constant" if k > 0.9 else "falls")
            A.append(f"Cost per pixel. An exponent of {k:.2f} means the work per pixel {growth}. A straightforward "
                     "course renderer walks from every pixel to every light, each walk as long as the distance, so "
                     "it costs pixels x lights x side: exponent 1.5. Exponents nearer 1 mean walks are being "
                     "skipped (obstacle-free boxes, radius culling) or cut short by shadows.")
        threads = int(max(r["threads"] for r in t.rows))
        for e in ("lights", "columns"):
            par = dict((x, s.median) for x, s in sd.series(sd.engine_rows(t, e), "pixels"))
            faster = [x for x, m in pts if x in par and par[x] < m]
            if faster:
                R.append(f"{LABELS[e].capitalize()} at {threads} threads is faster than sequential from "
                         f"{int(faster[0]**0.5)}x{int(faster[0]**0.5)} on" +
                         (" (crossover)." if faster[0] != pts[0][0] else " (every size measured)."))
            else:
                R.append(f"{LABELS[e].capitalize()} at {threads} threads is never faster than sequential here.")
    if "lights" in tables:
        t = tables["lights"]
        pts = [(x, s.median) for x, s in sd.series(sd.engine_rows(t, "sequential"), "lights")]
        if len(pts) >= 2:
            k = sd.loglog_slope(pts)
            R.append(f"Lights: the sequential time grows as lights^{k:.2f} from {int(pts[0][0])} to "
                     f"{int(pts[-1][0])} lights ({fmt_s(pts[0][1])} to {fmt_s(pts[-1][1])}).")
        one = min(r["lights"] for r in t.rows)
        l1 = sd.stat(sd.engine_rows(t, "lights", lights=one)).median
        c1 = sd.stat(sd.engine_rows(t, "columns", lights=one)).median
        s1 = sd.stat(sd.engine_rows(t, "sequential", lights=one)).median
        A.append(f"The light engine's granularity. With {int(one)} light(s) the light engine has at most "
                 f"{int(one)} thread(s) of work: {fmt_x(s1 / l1)} speedup against {fmt_x(s1 / c1)} for the column "
                 "engine. Its threads add their lights straight into the shared accumulator, a band of rows at "
                 "a time under that band's pthread mutex, so a thread never sees fewer lights than it would "
                 "alone and nothing is merged; but it cannot split fewer lights than threads, where the column "
                 "engine splits the columns.")
    if "density" in tables:
        t = tables["density"]
        pts = sd.series(sd.engine_rows(t, "sequential"), "density")
        if len(pts) >= 2:
            lo, hi = pts[0], pts[-1]
            walks = {d: sd.stat(sd.engine_rows(t, "sequential", density=d), "walks").median for d, _ in (lo, hi)}
            R.append(f"Density: sequential {fmt_s(lo[1].median)} at density {lo[0]:g} and {fmt_s(hi[1].median)} at "
                     f"{hi[0]:g}; walks per render {int(walks[lo[0]]):,} and {int(walks[hi[0]]):,}.")
            peak = max(pts, key=lambda p: p[1].median)
            A.append(f"Where the time goes. The slowest density is {peak[0]:g} ({fmt_s(peak[1].median)}). With no "
                     "obstacles every pair is lit by the obstacle-free test without walking; obstacles force walks, "
                     "and dense scenes end walks early (a shadowed walk stops at its first obstacle), so the time "
                     "follows the walks and steps counted in the CSV rather than the density itself.")
    if "cluster" in tables:
        t = tables["cluster"]
        seq = {lay: sd.stat(sd.engine_rows(t, "sequential", layout=lay)).median for lay in ("assignment", "cluster")}
        threads = int(max(r["threads"] for r in t.rows))
        parts = []
        for label, _, rows in cluster_variants(t)[1:]:
            s = {lay: seq[lay] / sd.stat(rows(lay)).median for lay in ("assignment", "cluster")}
            parts.append(f"{label} {fmt_x(s['assignment'])} spread, {fmt_x(s['cluster'])} clustered")
        A.append(f"Balance when lights cluster. At {threads} threads the speedups over sequential are: "
                 + "; ".join(parts) + ". With one contiguous block of columns per thread (the assignment's split) "
                 "and the lights in a group near the left edge the work per column is no longer even (walk "
                 "lengths, radius culling and shortcuts depend on the distance to the lights), so the thread whose "
                 "block lies far from the lights can finish early and wait; chunks of columns handed out as threads "
                 "free up spread the expensive columns over every thread, but each chunk repeats per-light work "
                 "(the speedups above say which wins on this machine; the engine's default is blocks). The light "
                 "engine splits lights, whose costs stay similar when they sit together.")
    summary = peer_summary(tables)
    if summary:
        for scene, strength, stats, diff in summary:
            c = stats.get("course")
            text = f"{scene.replace('.png', '')}, strength {strength:g}: course-exact {fmt_s(c.median)}" if c else scene
            if "naive" in stats and c:
                text += f", naive {fmt_s(stats['naive'].median)} ({fmt_x(stats['naive'].median / c.median)} slower)"
            if "libtcod" in stats and c:
                text += (f", libtcod {fmt_s(stats['libtcod'].median)} (course/libtcod "
                         f"{c.median / stats['libtcod'].median:.1f}); libtcod's image differs on "
                         f"{diff * 100:.2f}% of pixels")
            R.append(text + ".")
    if "sum" in tables:
        t = tables["sum"]
        seq = sd.stat(t.select(mode="sequential")).median
        pts = sd.series(t.select(mode="parallel"), "threads")
        best = min(pts, key=lambda p: p[1].median)
        worst = pts[-1]  # the most threads
        ok = all(r["correct"] == "true" for r in t.rows)
        R.append(f"Task 0 ({int(t.rows[0]['elements']):,} integers): sequential {fmt_s(seq)}; fastest parallel "
                 f"{fmt_s(best[1].median)} with {threads_text(best[0])} ({fmt_x(seq / best[1].median)}); "
                 f"{fmt_s(worst[1].median)} with {threads_text(worst[0])}; {len(t.rows)} sums, "
                 + ("all equal to the closed form." if ok else "SOME WRONG."))
        cores = int(t.context.get("cores", cores))
        best_x = seq / best[1].median
        text = (f"Task 0, the array sum, is a memory-bound loop: at best {fmt_x(best_x)} with "
                f"{threads_text(best[0])} on {cores} cores, and {threads_text(worst[0])} take "
                f"{worst[1].median / seq:.2f} times the sequential time; each extra thread costs a "
                "pthread_create and a join, which small chunks cannot repay.")
        if best_x > cores * 1.05:
            text += (f" A speedup above {cores} again marks a shared machine (load averages at the start: "
                     f"{t.context.get('load', 'not recorded')}), not parallel work.")
        A.append(text)
    return f


SCENE_NOTES = {"rooms": "1-pixel walls with doors", "pillars": "small square pillars",
               "diagonals": "1-pixel lines at random slopes", "soft": "area lights",
               "slits": "solid but for 2-pixel channels from the lights"}


def fmt_e(error):
    """A mean absolute error (0-255), three significant digits, trailing zeros kept (4.00, 0.390)."""
    return f"{error:#.3g}".rstrip(".")


def accuracy_findings(acc):
    """{"setup", "results", "analysis"}: the accuracy study in sentences, every number from its CSV;
    acc None: the study was not run."""
    if acc is None:
        absent = ("Accuracy: the accuracy study was not run for this folder (no accuracy.csv; tools/study runs "
                  "it with timing --accuracy).")
        return {"setup": absent, "results": absent, "analysis": None}
    truth = acc.truth or "the finest mode"
    kinds = sorted({r["check"] for r in acc.truth_check.values()}, reverse=True)
    check_text = " or ".join(("16 x 16 samples (point lights: samples converge to analytic coverage)" if n == 16
                              else f"its {n} x {n} render (area lights)") for n in kinds) or "nothing"
    scenes = "; ".join(f"{s}: {SCENE_NOTES[s]}" if s in SCENE_NOTES else s for s in acc.scenes)
    samples = sorted((int(m[len("samples"):]), m) for m in acc.modes
                     if m.startswith("samples") and m[len("samples"):].isdigit())
    setup = (f"The accuracy study (timing --accuracy, seed {acc.seed}, medians of {acc.reps}, sequential engine) "
             f"renders {len(acc.scenes)} generated scenes ({scenes}) in {len(acc.modes)} modes: fast, course or "
             "exact visibility with course shading; exact with precise shading"
             + (f", also with {', '.join(f'{n} x {n}' for n, _ in samples)} samples (samplesN)" if samples else "")
             + ("; analytic, the exact lit area of each pixel times the light at its centre" if "analytic" in acc.modes
                else "")
             + "; soft, the finest sampling with area lights, which the other modes treat as points. Every channel "
             f"of every pixel is compared with a ground truth ({truth}), itself checked against {check_text}.")
    t = {m: acc.seconds(m) for m in acc.modes}
    e = {m: acc.error(m) for m in acc.modes}
    by_time = sorted(acc.modes, key=lambda m: t[m])
    cheapest, dearest = by_time[0], by_time[-1]
    best = min(acc.modes, key=lambda m: e[m])
    text = ("Accuracy, per mode the time summed over the scenes and the mean absolute error (0-255) averaged "
            "over them: "
            + "; ".join(f"{m} {fmt_s(t[m])}, {fmt_e(e[m])}" for m in acc.modes) + ". "
            f"The cheapest is {cheapest}, the most accurate {best}"
            + (", which is also the most expensive. " if best == dearest else f"; the most expensive is {dearest}. ")
            + f"Pareto front (no other mode both faster and more accurate): {', '.join(acc.front)}")
    off = [m for m in acc.modes if m not in acc.front]
    if off:
        parts = []
        for m in off:
            beaten = [n for n in acc.front if t[n] <= t[m] and e[n] <= e[m]]
            parts.append(f"{m} (beaten by {', '.join(beaten)})")
        text += "; off it: " + ", ".join(parts)
    text += "."
    if "exact" in acc.modes and "course" in acc.modes:
        cheaper = [s for s in acc.scenes if acc.cell("exact", s, "seconds") <= acc.cell("course", s, "seconds")]
        closer = [s for s in acc.scenes if acc.cell("exact", s) < acc.cell("course", s)]
        n = len(acc.scenes)
        text += (" Exact visibility (the same sweep as the course model's) takes "
                 f"{t['exact'] / t['course']:.2f}x the course model's total time (no more on {len(cheaper)} of {n} "
                 "scenes) and is more accurate on "
                 + (f"all {n} scenes" if len(closer) == n else f"{len(closer)} of {n} scenes")
                 + " (" + ", ".join(f"{s} {fmt_e(acc.cell('exact', s))} against {fmt_e(acc.cell('course', s))}"
                                    for s in acc.scenes) + ").")
    if acc.truth_check:
        worst = max(acc.truth_check.values(), key=lambda r: r["mean_abs_error"])
        text += (f" The ground truth's check is within {fmt_e(worst['mean_abs_error'])} (mean abs) of it on every "
                 f"scene, the largest on {worst['scene']} ({worst['check']} x {worst['check']} samples).")
    results = text

    A = []
    if "exact" in e and "course" in e:
        ratios = {s: acc.cell("course", s) / acc.cell("exact", s) for s in acc.scenes}
        top = max(ratios, key=ratios.get)
        change = t["exact"] / t["course"]
        A.append("The course model walks from the light's pixel corner, so its shadows sit half a pixel off the "
                 "centre-to-centre line, and an obstacle in the 3x3 block around the receiver never blocks, so "
                 "1-pixel walls leak light into the pixel behind them. Exact visibility has neither flaw: "
                 f"{fmt_e(e['course'])} to {fmt_e(e['exact'])} "
                 + (f"in about the same time ({change:.2f}x)" if abs(change - 1) < 0.05 else f"for {change:.2f}x the time")
                 + f"; course errs {ratios[top]:.1f}x as much as exact on {top}"
                 + (f" ({SCENE_NOTES[top]})" if top in SCENE_NOTES else "")
                 + f", {min(ratios.values()):.2f}x on {min(ratios, key=ratios.get)}, the least.")
    if "exact" in e and "exact+precise" in e:
        gains = {s: acc.cell("exact", s) - acc.cell("exact+precise", s) for s in acc.scenes}
        change = (t["exact+precise"] / t["exact"] - 1) * 100
        top = max(gains, key=gains.get)
        A.append("Course shading truncates each light's share to 8 bits before adding (up to a level lost per light "
                 "and channel, faint lights dropped); precise shading adds in fixed point and rounds once: "
                 f"{fmt_e(e['exact'])} to {fmt_e(e['exact+precise'])} "
                 + (f"in about the same time ({change:+.0f}%)" if abs(change) < 5 else f"for {change:+.0f}% time")
                 + f", most on {top} "
                 f"({fmt_e(acc.cell('exact', top))} to {fmt_e(acc.cell('exact+precise', top))}).")
    if len(samples) >= 2:
        names = [m for _, m in samples]
        steps = list(zip(samples, samples[1:]))
        tr = ", ".join(f"{t[b] / t[a]:.1f}x" for (_, a), (_, b) in steps)
        pr = ", ".join(f"{(nb / na) ** 2:.0f}x" for (na, _), (nb, _) in steps)
        er = ", ".join(f"{e[a] / e[b]:.1f}x" for (_, a), (_, b) in steps)
        text = (f"N x N samples cost N^2 visibility decisions per pixel and light: from {' to '.join(names)} the "
                f"time grew {tr} (N^2: {pr}) while the mean error fell only {er}")
        point = [s for s in acc.scenes if "soft" in acc.modes and
                 acc.cell("soft", s) == acc.cell(names[-1], s)]
        area = [s for s in acc.scenes if s not in point]
        if point and area:
            pe = {m: sum(acc.cell(m, s) for s in point) / len(point) for m in names}
            text += (f"; on the {len(point)} scenes where soft and {names[-1]} agree (point lights: "
                     f"{', '.join(point)}) it fell "
                     + ", ".join(f"{pe[a] / pe[b]:.1f}x" for (_, a), (_, b) in steps)
                     + " (sharper shadow edges), on scene " + ", ".join(area) + " hardly ("
                     + ", ".join(" to ".join(fmt_e(acc.cell(m, s)) for m in names) for s in area)
                     + "): a point light, however finely sampled, casts no penumbra")
        A.append(text + ".")
        if "soft" in acc.modes and point and area:
            s8 = names[-1]
            A.append("Soft shadows only matter where lights have area: on scene "
                     f"{', '.join(area)}, mode soft cuts the error "
                     + ", ".join(f"from {fmt_e(acc.cell(s8, s))} to {fmt_e(acc.cell('soft', s))} for "
                                 f"{acc.cell('soft', s, 'seconds') / acc.cell(s8, s, 'seconds'):.1f}x the time"
                                 for s in area)
                     + f" of {s8}; on the other scenes its error equals {s8}'s (their lights are points).")
    if "analytic" in e and "exact+precise" in e:
        ratio = {sc: acc.cell("analytic", sc, "seconds") / acc.cell("exact+precise", sc, "seconds")
                 for sc in acc.scenes}
        worst = max(ratio, key=ratio.get)
        text = ("Analytic coverage runs the exact sweep once per light and computes an area only where a shadow "
                "edge or a solid cell below cuts a pixel, so it costs about what exact+precise costs: "
                f"{t['analytic'] / t['exact+precise']:.2f}x its total time, {ratio[worst]:.2f}x on {worst} "
                "(single medians of this run)")
        finer = [m for _, m in samples if e[m] > e["analytic"]]
        if finer:
            text += (f", for a mean error of {fmt_e(e['analytic'])} against {', '.join(f'{m} {fmt_e(e[m])}' for m in finer)}"
                     " (the point-light scenes' truth is analytic coverage itself: the error left is the soft "
                     "scene's missing penumbra)")
        A.append(text + ".")
    analysis = "Why accuracy costs what it does. " + " ".join(A) if A else None
    return {"setup": setup, "results": results, "analysis": analysis}


# ---------------------------------------------------------------- the PDF

IMPLEMENTATION = (
    "raycaster lights a 2D scene (a PNG whose pixels with r+g+b < 10 are solid) with point lights: a pixel "
    "receives colour x exp(-d^2/strength) from every light whose course walk reaches it, summed per channel with "
    "saturation and shaded by the pixel's own colour. One kernel decides what one light gives to one box of "
    "pixels. It cuts each light's reach exactly (beyond it every contribution truncates to 0) and decides "
    "visibility by one integer sweep per light and octant: the lit directions are kept as windows between "
    "rational slopes, narrowed by the obstacle cells the course walk would test, so every pixel is decided "
    "without a walk except the few rays through an obstacle's corner where the walk's own rounding decides "
    "(counted as walks in the CSV). Three "
    "schedulers share it: sequential (no threading code), light-parallel (pthreads, each a contiguous share of "
    "the lights added straight into the shared accumulator a band of rows at a time, under that band's pthread "
    "mutex) and column-parallel "
    "(pthreads; by default one contiguous block of columns per thread, the assignment's split, or on request "
    "chunks of columns handed to whichever thread is free; no merge). Every engine gives the same bits; the "
    "harness checks that every measured image equals the course-exact one.")

IMPLEMENTATION_ACCURACY = (
    "Beyond the course model, options choose exact visibility (the open segment between the two pixel centres, "
    "decided in integers by the same sweep), precise shading (every light summed in fixed point, rounded once), N x N "
    "samples per pixel, and area lights (a radius), sampled for soft shadows. An approximate 'fast' visibility "
    "mode (and the 'draft' quality) was retired once the exact sweep cost less than it and erred less.")

SETUP_FIXED = (
    "The harness `timing` generates seeded scenes (discs of obstacles added until the density is reached, lights "
    "kept on open floor) with lights in the assignment's layout (two columns at w/4 and 3w/4, rows spread "
    "evenly, one in the middle when odd), times only the render call with a steady clock after warm-up runs, "
    "interleaves the repetitions across engines (a run whose renders exceed the --config-budget seconds stops "
    "repeating early, keeping at least one), and writes one CSV row per render with the kernel's counters. "
    "Plots show the median and the min-max spread. The naive peer is the same library with pruning off; the "
    "libtcod peer computes FOV_SHADOW per light over its reach and applies the same colour arithmetic.")


def style(ax, legend=True):
    if legend:
        ax.legend(fontsize=6.5, loc="best")
    ax.grid(True, alpha=0.3)
    ax.tick_params(which="both", labelsize=7)
    ax.xaxis.label.set_size(7.5)
    ax.yaxis.label.set_size(7.5)


# The page: A4, 1.5 cm margins; the footer (the machine) sits in the bottom margin.
PAGE_W, PAGE_H = A4
MARGIN = 1.5 * cm
FRAME_W = PAGE_W - 2 * MARGIN
FRAME_H = PAGE_H - 2 * MARGIN
BASE = getSampleStyleSheet()
STYLES = {
    "title": ParagraphStyle("title", parent=BASE["Title"], fontSize=15, leading=18, spaceAfter=4, alignment=0),
    "h": ParagraphStyle("h", parent=BASE["Heading2"], fontSize=12, leading=14, spaceBefore=4, spaceAfter=3),
    "body": ParagraphStyle("body", parent=BASE["BodyText"], fontSize=8.2, leading=10.2, spaceAfter=4),
    "bullet": ParagraphStyle("bullet", parent=BASE["BodyText"], fontSize=7.9, leading=9.8, spaceAfter=3,
                             leftIndent=9, bulletIndent=0),
    "cell": ParagraphStyle("cell", parent=BASE["BodyText"], fontSize=6.6, leading=7.9),
}


def para(text, kind="body"):
    """A flowing paragraph of plain text (escaped: the findings hold '<' and '&')."""
    return Paragraph(escape(text), STYLES[kind], bulletText="-" if kind == "bullet" else None)


def figure(draw, ncols, height_cm):
    """A row of `ncols` matplotlib panels, drawn by draw(axes), as a flowable image the frame's width wide."""
    width_in, height_in = FRAME_W / inch, height_cm / 2.54
    fig, axes = plt.subplots(1, ncols, figsize=(width_in, height_in), squeeze=False)
    draw(list(axes[0]))
    fig.tight_layout(pad=0.4, w_pad=1.5)
    data = io.BytesIO()
    fig.savefig(data, format="png", dpi=220)
    plt.close(fig)
    data.seek(0)
    return Image(data, width=FRAME_W, height=height_cm * cm)


def runs_table(tables, acc):
    """One row per CSV: the renders it holds, the most repetitions of a run, the command that wrote it."""
    rows = [[Paragraph(f"<b>{h}</b>", STYLES["cell"]) for h in ("CSV", "renders", "reps", "command")]]
    for name in ("threads", "size", "lights", "density", "cluster", "peers", "peers42", "sum"):
        if name in tables:
            t = tables[name]
            reps = int(max(r["rep"] for r in t.rows)) + 1
            # Paths shortened to file names: the folders say nothing about the measurement.
            command = " ".join(os.path.basename(w) if "/" in w else w for w in t.context.get("command", "").split(" "))
            rows.append([name, str(len(t.rows)), str(reps), Paragraph(escape(command), STYLES["cell"])])
    if acc is not None:
        rows.append(["accuracy", f"{len(acc.cells) + len(acc.truth_check)} rows", str(acc.reps),
                     Paragraph(escape(f"{len(acc.modes)} modes x {len(acc.scenes)} scenes + {len(acc.truth_check)} "
                                      f"convergence checks; timing --accuracy --seed {acc.seed} --reps {acc.reps}"),
                               STYLES["cell"])])
    table = Table(rows, colWidths=[1.6 * cm, 1.6 * cm, 1.0 * cm, FRAME_W - 4.2 * cm], repeatRows=1)
    table.setStyle(TableStyle([
        ("FONTSIZE", (0, 0), (-1, -1), 6.6),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("LINEBELOW", (0, 0), (-1, 0), 0.6, colors.black),
        ("LINEBELOW", (0, -1), (-1, -1), 0.6, colors.black),
        ("ROWBACKGROUNDS", (0, 1), (-1, -1), [colors.white, colors.HexColor("#f2f2f2")]),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]))
    return table


def page(flowables):
    """One page of the write-up: its flowables shrunk as a whole if they would not fit (never a fourth page),
    then a page break."""
    return [KeepInFrame(FRAME_W, FRAME_H, flowables, mode="shrink"), PageBreak()]


def write_pdf(tables, path, elapsed, acc=None):
    """The write-up: three A4 pages (Implementation and Experimental setup; Results; Analysis), typeset by
    ReportLab's Platypus: paragraphs flow, figures are matplotlib rows, every number comes from the CSVs."""
    f = findings(tables)
    fa = accuracy_findings(acc)
    context = next(iter(tables.values())).context
    footer = "Machine: " + sd.machine_line(context)

    def panel_row(pair, height_cm):
        def draw(axes):
            for ax, (n, draw_panel) in zip(axes, pair):
                draw_panel(ax, tables.get(n))
                ax.set_title(textwrap.fill(ax.get_title(), 62), fontsize=7)
                style(ax, legend=n != "accuracy")
            for ax in axes[len(pair):]:
                ax.set_visible(False)
        return figure(draw, 2, height_cm)

    # The figures in reading order, two to a row: page 1 takes the first row.
    panels = [(n, d) for n, d in (("threads", draw_threads), ("size", draw_size), ("lights", draw_lights),
                                  ("density", draw_density), ("cluster", draw_cluster)) if n in tables]
    if acc is not None:
        panels.append(("accuracy", lambda ax, _: draw_accuracy(ax, acc, fontsize=6.5)))

    first = [para("raycaster: performance and accuracy study", "title"),
             para("Implementation", "h"), para(IMPLEMENTATION), para(IMPLEMENTATION_ACCURACY),
             para("Experimental setup", "h"),
             para(f"Machine: {context.get('cpu', 'unknown')}, {context.get('cores', '?')} online cores; compiler "
                  f"{context.get('compiler', '?')}, build type {context.get('build_type', '?')}; commit "
                  f"{context.get('commit', 'unknown')}; measured {context.get('date', '?')}; load averages at the "
                  f"start {context.get('load', 'not recorded')} (1, 5, 15 min)"
                  + (f"; the study took {elapsed} s." if elapsed else "."))]
    chunks = sorted({sd.default_chunk(t) for n, t in tables.items()
                     if n not in ("cluster", "sum") and any(r["engine"] == "columns" for r in t.rows)})
    first.append(para(SETUP_FIXED + (" In the sweeps the column engine split the columns into "
                                     + " or ".join(sd.chunk_text(c) for c in chunks)
                                     + "; the load-balance sweep compares chunkings." if chunks else "")))
    first += [para(fa["setup"]), Spacer(1, 2), runs_table(tables, acc), Spacer(1, 6)]
    if panels:
        first.append(panel_row(panels[:2], 6.6))

    second = [para("Results", "h")] + [para(line, "bullet") for line in f["results"] + [fa["results"]]]
    rest = panels[2:]
    for i in range(0, len(rest), 2):
        second += [Spacer(1, 4), panel_row(rest[i:i + 2], 6.4)]

    third = [para("Analysis", "h")] + [para(line) for line in f["analysis"] + ([fa["analysis"]] if fa["analysis"]
                                                                                else [])]
    if "threads" in tables:
        def speedup(axes):
            draw_speedup(axes[0], axes[1], tables["threads"], int(tables["threads"].context.get("cores", "1")))
            style(axes[0])
            style(axes[1], legend=False)
        third += [Spacer(1, 4), figure(speedup, 2, 5.2)]
    bottom = [n for n in ("peers", "sum") if n in tables]
    if bottom:
        def peers_and_sum(axes):
            for ax, n in zip(axes, bottom):
                if n == "peers":
                    draw_peers(ax, tables)
                    ax.set_title("Peers, 400x400 course scenes, 8 lights", fontsize=7)
                else:
                    draw_sum(ax, tables["sum"])
                    ax.set_title(ax.get_title(), fontsize=7)
                style(ax)
        third += [Spacer(1, 4), figure(peers_and_sum, len(bottom), 5.6)]

    def on_page(canvas, doc):
        canvas.saveState()
        canvas.setFont("Helvetica", 6.5)
        canvas.setFillColor(colors.HexColor("#555555"))
        canvas.drawString(MARGIN, 0.8 * cm, footer)
        canvas.drawRightString(PAGE_W - MARGIN, 0.8 * cm, f"{doc.page}")
        canvas.restoreState()

    doc = SimpleDocTemplate(path, pagesize=A4, leftMargin=MARGIN, rightMargin=MARGIN, topMargin=MARGIN,
                            bottomMargin=MARGIN, title="raycaster: performance and accuracy study")
    story = page(first) + page(second) + page(third)
    story.pop()  # no empty page after the last
    doc.build(story, onFirstPage=on_page, onLaterPages=on_page)
    return path


def accuracy_table(acc):
    """Markdown lines: one row per mode, time and error in total and per scene, from the accuracy CSV."""
    lines = ["| mode | seconds (sum over scenes) | mean abs error (mean over scenes) | "
             + " | ".join(f"{s}: seconds, error" for s in acc.scenes) + " | Pareto front |",
             "|---" * (4 + len(acc.scenes)) + "|"]
    for m in acc.modes:
        cells = [m, fmt_e(acc.seconds(m)), fmt_e(acc.error(m))]
        cells += [f"{fmt_e(acc.cell(m, s, 'seconds'))}, {fmt_e(acc.cell(m, s))}" for s in acc.scenes]
        cells.append("yes" if m in acc.front else "no")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def write_summary(tables, path, acc=None):
    """A markdown digest for the README: the peers table, the accuracy table and the findings, all from
    the CSVs."""
    any_table = next(iter(tables.values()))
    lines = [f"Machine: {sd.machine_line(any_table.context)}", ""]
    summary = peer_summary(tables)
    if summary:
        lines += ["| scene | strength | course-exact, 1 thread | naive walk | libtcod FOV_SHADOW | naive / course | "
                  "course / libtcod | libtcod pixels differing | 2-thread speedup (lights, columns) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for scene, strength, stats, diff in summary:
            c = stats.get("course")
            n = stats.get("naive")
            l = stats.get("libtcod")
            cells = [scene.replace(".png", ""), f"{strength:g}", fmt_s(c.median) if c else "-",
                     fmt_s(n.median) if n else "-", fmt_s(l.median) if l else "-",
                     fmt_x(n.median / c.median) if n and c else "-",
                     f"{c.median / l.median:.2f}" if c and l else "-",
                     f"{diff * 100:.2f}%" if diff is not None else "-"]
            sp = []
            for e in ("lights", "columns"):
                one, two = stats.get(f"{e}1"), stats.get(f"{e}2")
                sp.append(fmt_x(one.median / two.median) if one and two else "-")
            cells.append(", ".join(sp))
            lines.append("| " + " | ".join(cells) + " |")
        by = {(sc, st): stats for sc, st, stats, _ in summary}
        for sc, st in by:
            if st == 42 and (sc, 1e5) in by and "course" in by[(sc, 1e5)] and "course" in by[(sc, st)]:
                ratio = by[(sc, st)]["course"].median / by[(sc, 1e5)]["course"].median
                lines.append("")
                lines.append(f"{sc.replace('.png', '')}: strength 42 renders in {ratio * 100:.1f}% of the time of "
                             "strength 1e5 (course-exact, 1 thread, medians).")
        lines.append("")
    if acc is not None:
        lines += [f"Accuracy study ({acc.context.get('study', '')}):", ""] + accuracy_table(acc) + [""]
    f = findings(tables)
    fa = accuracy_findings(acc)
    lines += ["Results:", ""] + [f"- {x}" for x in f["results"] + [fa["results"]]]
    if fa["analysis"]:
        lines += ["", "Accuracy analysis:", "", fa["analysis"]]
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")
    return path


def main():
    parser = argparse.ArgumentParser(description="Plots and the write-up of a timing study")
    parser.add_argument("--csv-dir", required=True, help="the folder tools/study wrote its CSVs into")
    parser.add_argument("--out", help="where the PNGs and the PDF go (default: the CSV folder)")
    parser.add_argument("--no-pdf", action="store_true", help="only the PNGs")
    parser.add_argument("--elapsed", type=int, default=0, help="seconds the sweeps took (quoted in the PDF)")
    args = parser.parse_args()
    out = args.out or args.csv_dir
    os.makedirs(out, exist_ok=True)
    try:
        tables = sd.load(args.csv_dir)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"plot_study: {e}\n")
        return 1
    if not tables:
        sys.stderr.write(f"plot_study: no study CSVs (threads.csv, size.csv, ...) in {args.csv_dir}\n")
        return 1
    try:
        acc = sd.load_accuracy(args.csv_dir)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"plot_study: {e}\n")
        return 1
    for path in write_pngs(tables, out, acc):
        print(path)
    print(write_summary(tables, os.path.join(out, "summary.md"), acc))
    if not args.no_pdf:
        print(write_pdf(tables, os.path.join(out, "raycast_writeup.pdf"), args.elapsed, acc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
