"""The tables and figures of the robustness sweeps (scripts/robustness-sweeps.sh).

    python3 -m basereact.reports robustness OUT

OUT is the sweeps' directory: OUT/gain/sigma<s>/ and OUT/compensators/sigma<s>/, each a Monte
Carlo bench (`basereact bench --seeds N --sweep 'realism.payload.arm_masses=[...]'`). Reads each
bench's distributions.csv (io/distributions.h); prints markdown and writes OUT/gain.{dat,gp,png,svg}
and OUT/compensators.{dat,gp,png,svg} (gnuplot).
"""

import csv
import re
import subprocess
from pathlib import Path

from . import common

PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"]


def load(sweep_dir):
    """({(sigma, scenario, payload, planner): row}, planners in the order first run) of every
    bench under sweep_dir."""
    rows, planners = {}, []
    for bench in sorted(Path(sweep_dir).glob("sigma*")):
        sigma = float(bench.name[len("sigma"):])
        f = bench / "distributions.csv"
        if not f.exists():
            continue
        with f.open(newline="") as fh:
            for r in csv.DictReader(fh):
                m = re.search(r"realism\.payload\.arm_masses=([0-9.e+-]+)", r["sweep"])
                payload = float(m.group(1)) if m else 0.0
                rows[(sigma, r["scenario"], payload, r["planner"])] = r
                planners.append(r["planner"])
    return rows, list(dict.fromkeys(planners))


def num(text, fmt="{:.3g}"):
    """A CSV number formatted by `fmt`, "-" when empty."""
    return "-" if text in ("", None) else fmt.format(float(text))


def axes(rows):
    """The sorted sigmas, scenarios and payloads of `rows`."""
    sigmas = sorted({k[0] for k in rows})
    scenarios = sorted({k[1] for k in rows})
    payloads = sorted({k[2] for k in rows})
    return sigmas, scenarios, payloads


def table(rows, planners, what, intro, median, spread, counted):
    """Per scenario: rows planner x payload, columns sigma; a cell `median (spread)` and the
    counts of `counted` columns that are not zero. Returns the lines."""
    sigmas, scenarios, payloads = axes(rows)
    seeds = max(int(r["runs"]) for r in rows.values())
    out = [f"#### {what} over {seeds} seeds, mounted base\n", intro + "\n"]
    for scenario in scenarios:
        out.append(f"**{scenario}**\n")
        out += common.table_header(["planner", "payload"] + [f"σ {s:.0%}" for s in sigmas])
        for p in planners:
            for m in payloads:
                cells = []
                for s in sigmas:
                    r = rows.get((s, scenario, m, p))
                    if r is None:
                        cells.append("-")
                        continue
                    cell = f"{num(r[median])} ({num(r[spread])})"
                    for column, label in counted:
                        if int(r[column]):
                            cell += f", {r[column]} {label}"
                    cells.append(cell)
                out.append(common.table_row([p, f"{m:g}×"] + cells))
        out.append("")
    return out


def gain_table(rows, planners):
    """The lines of the gain table (planners but unoptimized)."""
    return table(rows, planners, "Gain over unoptimized: median (p10)",
                 "Rows: planner and payload (× the arm's mass); columns: model error σ. A cell "
                 "says how many times lower than unoptimized's the planner's ∫G dt is, paired "
                 "seed by seed; `n failed` when some seeds did not finish ok.",
                 "gain_median", "gain_p10", [("failed", "failed")])


def compensator_table(rows, planners):
    """The lines of the compensators' residual table."""
    return table(rows, planners,
                 "Compensators under \"flight\": residual median (p90), saturated runs",
                 "The residual is the compensated ∫G dt over the arm's own ∫G dt in the same "
                 "run (1: nothing removed; above 1: the compensator adds reaction). `k saturated` "
                 "counts the runs in which a device saturated.",
                 "residual_median", "residual_p90",
                 [("saturated", "saturated"), ("failed", "failed")])


def q(text):
    """`text` as a gnuplot single-quoted string (a quote is doubled)."""
    return "'" + str(text).replace("'", "''") + "'"


def figure(out, name, rows, planners, column, ylabel, title):
    """Writes OUT/name.{dat,gp} and, with gnuplot, OUT/name.{png,svg}: a grid of panels (rows:
    scenarios, columns: payloads), x: sigma (%), a line per planner. Returns the .gp path."""
    sigmas, scenarios, payloads = axes(rows)
    dat = out / f"{name}.dat"
    blocks = []
    with dat.open("w") as f:
        f.write(f"# {title}: blocks per (scenario, payload, planner): sigma (%), {column}\n")
        for sc in scenarios:
            for m in payloads:
                for p in planners:
                    f.write(f"# {sc} payload {m:g} {p}\n")
                    for s in sigmas:
                        r = rows.get((s, sc, m, p))
                        v = r[column] if r and r[column] not in ("", "inf") else "NaN"
                        f.write(f"{100 * s:g} {v}\n")
                    f.write("\n\n")
                    blocks.append((sc, m, p))
    gp = out / f"{name}.gp"
    lines = [
        f"# {title}; written by python3 -m basereact.reports robustness from {out}",
        "set encoding utf8",
        "do for [fmt in 'png svg'] {",
        "  if (fmt eq 'png') { set terminal pngcairo size 1200,1000 font 'DejaVu Sans,10' }",
        "  if (fmt eq 'svg') { set terminal svg size 1200,1000 font 'DejaVu Sans,10' }",
        f"  set output '{out / name}.'.fmt",
        f"  set multiplot layout {len(scenarios)},{len(payloads)} title {q(title)}",
        "  set logscale y",
        "  set grid",
        "  set xlabel 'model error σ (%)'",
        f"  set ylabel {q(ylabel)}",
        "  set key top left font ',8'",
    ]
    for sc in scenarios:
        for m in payloads:
            lines.append(f"  set title {q(f'{sc}, payload {m:g}× the arm')}")
            plots = []
            finite = False
            for i, (bsc, bm, p) in enumerate(blocks):
                if bsc == sc and bm == m:
                    c = PALETTE[planners.index(p) % len(PALETTE)]
                    plots.append(f"'{dat}' index {i} using 1:2 with linespoints lw 2 pt 7 "
                                 f"lc rgb '{c}' title {q(p)}")
                    finite = finite or any(
                        (r := rows.get((s, sc, m, p))) and r[column] not in ("", "inf")
                        for s in sigmas)
            if finite:
                lines.append("  plot " + ", ".join(plots))
            else:  # every run failed: say so (gnuplot refuses a plot with no point)
                lines += ["  unset logscale y",
                          "  set label 1 'no run finished ok' at graph 0.5, 0.5 center",
                          "  plot [0:*][0:1] -1 notitle",
                          "  unset label 1", "  set logscale y"]
    lines += ["  unset multiplot", "  set output", "}"]
    gp.write_text("\n".join(lines) + "\n")
    subprocess.run(["gnuplot", "-d", str(gp)], check=True)
    return gp


def report(out, order=None, figures=True):
    """The markdown of the sweeps under OUT (and, with `figures`, their figures in OUT).

    The gain table's rows: the gain benches' planners but unoptimized; the compensators': the
    compensator benches' planners; each as run, sorted by `order` (common.resolve_order)."""
    out = common.bench_dir(out).resolve()
    gain, gain_planners = load(out / "gain")
    compensators, comp_planners = load(out / "compensators")
    if not gain and not compensators:
        raise common.BadInput(
            f"{out}: no gain/sigma*/ or compensators/sigma*/ benches with distributions.csv")
    order = common.resolve_order(order)
    gain_planners = [p for p in common.ordered(gain_planners, order)
                     if p != common.REFERENCE_PLANNER]
    comp_planners = common.ordered(comp_planners, order)
    lines = []
    if gain:
        lines += gain_table(gain, gain_planners)
        if figures:
            figure(out, "gain", gain, gain_planners, "gain_median",
                   "gain over unoptimized (median)",
                   "Gain over unoptimized against model error and payload")
            lines.append(f"Figure: {out / 'gain.png'}\n")
    if compensators:
        lines += compensator_table(compensators, comp_planners)
        if figures:
            figure(out, "compensators", compensators, comp_planners, "residual_median",
                   "residual ∫G / arm's own ∫G (median)",
                   "Compensators under flight: residual against model error and payload")
            lines.append(f"Figure: {out / 'compensators.png'}\n")
    return common.text(lines)


def main(argv):
    """Prints report(OUT) (its figures written); 2 unless one argument."""
    return common.print_report(report, argv, 1, __doc__)
