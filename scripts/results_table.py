#!/usr/bin/python3
"""Markdown tables from `fragkit study` results (REPORT/results.csv), for the README and docs.

    results_table.py study REPORT/results.csv [--into FILE --marker NAME]
    results_table.py friction OUT/friction [--study REPORT/results.csv] [--into FILE --marker NAME]
    results_table.py peer REPORT/results.csv [--into FILE --marker NAME]
    results_table.py criteria REPORT/results.csv [--into FILE --marker NAME]
    results_table.py modes TEST_OUTPUT [--into FILE --marker NAME]   (scripts/modes-table.sh)
    results_table.py perf bench/results/figures.csv [--into FILE --marker NAME]
    results_table.py seeds REPORT/results.json [--runs REPORT/results.csv] [--into FILE --marker NAME]
    results_table.py cluster bench/results/cluster.csv [--into FILE --marker NAME]   (bench/cluster.sh)
    results_table.py scale bench/results/scale.csv [--into FILE --marker NAME]   (bench/scale.sh)

With --into, the table replaces what lies between the lines `<!-- NAME:begin -->` and
`<!-- NAME:end -->` of FILE; without, it is printed. Every number comes from the CSV files.
"""
import argparse
import collections
import json
import csv
import os
import re
import sys

STOP = {"load_drop": "load drop", "escaped": "**escaped**"}

# ../shared/data/packings/yade_study.md: YADE 2023.02a on the shared 7200-ball packing.
YADE = {
    "diametral_plate": (9.22, 0.98, 2, 3142),
    "diametral_cylinder": (8.54, 1.10, 2, 2646),
    "diametral_linear": (3.67, 1.00, 1, 865),
    "three_alpha20_plate": (10.67, 0.89, 1, 2721),
    "three_alpha30_plate": (11.34, 0.94, 1, 2995),
    "three_alpha45_plate": (14.53, 1.18, 2, 4337),
    "three_alpha60_plate": (15.30, 1.41, 1, 6969),
    "four90_plate": (16.08, 1.59, 3, 7747),
    "four90_linear": (3.21, 0.79, 1, 1991),
    "eight_plate": (13.72, 1.40, 2, 9738),
}
ORDER = ["diametral_plate", "diametral_cylinder", "diametral_linear"] + [
    f"three_alpha{a}_{k}" for k in ("plate", "linear") for a in (20, 30, 45, 60)
] + ["four90_plate", "four90_linear", "eight_plate"]


def rows_of(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {r["case"]: r for r in rows}


def base_of(name):
    """A study run's configuration and seed: "four90_plate_seed2" -> ("four90_plate", 2); a
    name without a seed suffix (a one-packing study) is seed 0."""
    m = re.fullmatch(r"(.+)_seed(\d+)", name)
    return (m.group(1), int(m.group(2))) if m else (name, 0)


def ordered(names):
    """The study's configurations in mission.md's order, each one's seeds in turn; other names
    after them, sorted."""
    def key(n):
        base, seed = base_of(n)
        return (ORDER.index(base) if base in ORDER else len(ORDER), "" if base in ORDER else base, seed)
    return sorted(names, key=key)


def stop(r):
    if r["stop_reason"] == "max_travel":
        return "travel cap after a load drop" if r["broke"] == "yes" else "travel cap, **no load drop**"
    return STOP.get(r["stop_reason"], r["stop_reason"])


def study_table(results):
    rows = rows_of(results)
    out = ["| case | walls | contact | how it ended | peak (kN) | travel at peak (mm) | "
           "drift at peak (mm) | main fragments (judged) | crack mode (judged) | broken tensile / shear |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for n in ordered(rows):
        r = rows[n]
        peak = f"{float(r['peak_load_kN']):.2f}"
        if r["broke"] != "yes":
            peak = f"({peak}: not a strength)"
        out.append(f"| {n} | {r['walls']} | {r['contact']} | {stop(r)} | {peak} | "
                   f"{float(r['travel_at_peak_mm']):.3f} | {float(r['drift_at_peak_mm']):.2f} | "
                   f"{r['main_fragments']} | {r.get('crack_mode_detail') or r['crack_mode']} | {r['broken_tensile']} / "
                   f"{r['broken_shear']} |")
    return "\n".join(out)


def friction_table(folder, study):
    rows = rows_of(os.path.join(folder, "report", "results.csv"))
    by = {}
    for name, r in rows.items():
        m = re.fullmatch(r"(.+)_mu([0-9.]+)", name)
        if m:
            by.setdefault(m.group(1), {})[m.group(2)] = r
    if study:  # the study's own runs on the packing the friction cases use (seed 1)
        for name, r in rows_of(study).items():
            base, seed = base_of(name)
            if base in by and seed in (0, 1):
                by[base].setdefault("0.5", r)
    out = ["| case | wall friction | how it ended | peak (kN) | travel at peak (mm) | "
           "drift at peak (mm) | largest drift before the drop (mm) | main fragments | crack mode |",
           "|---|---|---|---|---|---|---|---|---|"]
    for n in ordered(by):
        for mu in sorted(by[n], key=float):
            r = by[n][mu]
            out.append(f"| {n} | {mu} | {stop(r)} | {float(r['peak_load_kN']):.2f} | "
                       f"{float(r['travel_at_peak_mm']):.3f} | {float(r['drift_at_peak_mm']):.2f} | "
                       f"{float(r['max_drift_before_drop_mm']):.2f} | {r['main_fragments']} | "
                       f"{r['crack_mode']} |")
    return "\n".join(out)


def peer_table(results):
    rows = rows_of(results)
    out = ["| case | YADE peak (kN) | fragkit peak (kN) | difference | YADE travel (mm) | "
           "fragkit travel (mm) | YADE main fragments | fragkit main fragments | "
           "YADE broken bonds | fragkit broken bonds | fragkit: how it ended, drift at peak (mm) |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for n in ordered(YADE):
        if n not in rows:
            continue
        r, (yp, yt, yf, yb) = rows[n], YADE[n]
        p = float(r["peak_load_kN"])
        broken = int(r["broken_tensile"]) + int(r["broken_shear"])
        out.append(f"| {n} | {yp:.2f} | {p:.2f} | {100 * (p / yp - 1):+.1f}% | {yt:.2f} | "
                   f"{float(r['travel_at_peak_mm']):.2f} | {yf} | {r['main_fragments']} | {yb} | "
                   f"{broken} | {stop(r)}, {float(r['drift_at_peak_mm']):.2f} |")
    return "\n".join(out)


def criteria_table(results):
    rows = rows_of(results)
    names = ("brazilian", "tsoungui", "sukumaran")
    out = ["| case | how it ended | observed peak (kN) | " +
           " | ".join(f"{n}: predicted (kN), verdict" for n in names) + " |",
           "|---|---|---|" + "---|" * len(names)]
    for n in ordered(rows):
        r = rows[n]
        cells = []
        for c in names:
            p, v = r[f"{c}_predicted_kN"], r[f"{c}_verdict"]
            # A scored row without a load predicted no failure (Tsoungui under confinement).
            lead = f"{float(p):.2f}, " if p else ("no failure predicted, " if v in ("agrees", "disagrees") else "")
            cells.append(lead + v)
        out.append(f"| {n} | {stop(r)} | {float(r['peak_load_kN']):.2f} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def modes_table(output):
    """The confusion matrix and disagreements that Modes.TheLabelledRealRuns... printed."""
    lines = open(output).read().splitlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("| by eye"))
    stop = next(k for k in range(start, len(lines)) if lines[k].startswith("["))
    return "\n".join(lines[start:stop]).strip()


def perf_table(figures):
    """The latest recorded value of each benchmark figure (bench/README.md says how each is
    measured), with its date, commit and command."""
    with open(figures, newline="") as f:
        rows = list(csv.DictReader(f))
    latest = {}
    for r in rows:  # the file is in recording order: a later row replaces an earlier one
        latest[(r["benchmark"], r["figure"])] = r
    out = ["| benchmark | figure | value | measured | command |", "|---|---|---|---|---|"]
    for r in latest.values():
        out.append(f"| {r['benchmark']} | {r['figure']} | {r['value']} {r['unit']} | "
                   f"{r['date']}, {r['commit']} | `{r['command']}` |")
    return "\n".join(out)


def seeds_table(results, runs=None):
    """Each configuration over its packing seeds (results.json 'statistics'), then the findings.
    With RUNS (the study's results.csv), also how each configuration's runs ended and the
    largest drift of the grain at a peak: a strength is only one where the grain stayed put."""
    j = json.load(open(results))
    stats = j["statistics"]
    ended, drift = {}, {}
    if runs:
        for name, r in rows_of(runs).items():
            base = base_of(name)[0]
            ended.setdefault(base, collections.Counter())[stop(r)] += 1
            drift[base] = max(drift.get(base, 0.0), float(r["drift_at_peak_mm"]))

    def spread(v, fmt):
        if v["n"] == 0:
            return "-"
        # Peaks, travels and fragment counts are never negative: the interval is shown cut at 0.
        lo, hi = max(0.0, v["mean"] - v["ci95_half_width"]), v["mean"] + v["ci95_half_width"]
        return f"{v['mean']:{fmt}} ± {v['sd']:{fmt}} [{lo:{fmt}}, {hi:{fmt}}]"

    extra = " how they ended | largest drift at peak (mm) |" if runs else ""
    out = [f"| case | seeds (broke) | peak (kN) | travel at peak (mm) | main fragments | crack modes |{extra}",
           "|---|---|---|---|---|---|" + ("---|---|" if runs else "")]
    for n in ordered(stats):
        s = stats[n]
        modes = ", ".join(f"{m} {round(share * s['seeds'])}/{s['seeds']}"
                          for m, share in sorted(s["crack_mode_shares"].items(), key=lambda kv: -kv[1]))
        row = (f"| {n} | {s['seeds']} ({s['broke']}) | {spread(s['peak_load_kN'], '.2f')} | "
               f"{spread(s['travel_at_peak_mm'], '.3f')} | {spread(s['main_fragments'], '.1f')} | {modes} |")
        if runs:
            how = ", ".join(f"{k} {v}" for k, v in ended.get(n, collections.Counter()).most_common())
            row += f" {how} | {drift.get(n, float('nan')):.2f} |"
        out.append(row)
    out.append("")
    out += [f"- {f}" for f in j["findings"]]
    return "\n".join(out)


def cluster_table(timings):
    """The latest timing of each configuration of bench/cluster.sh, with its ratio to the
    one-process run of the same commit."""
    with open(timings, newline="") as f:
        rows = list(csv.DictReader(f))
    latest = {}
    for r in rows:
        latest[r["configuration"]] = r
    one = latest.get("one process, --jobs 2")
    out = ["| configuration | runs | wall time (s) | / one process | measured |", "|---|---|---|---|---|"]
    for r in latest.values():
        ratio = f"{float(r['wall_s']) / float(one['wall_s']):.2f}" if one and one["commit"] == r["commit"] else "-"
        out.append(f"| `{r['configuration']}` | {r['runs']} | {r['wall_s']} | {ratio} | {r['date']}, {r['commit']} |")
    return "\n".join(out)


def scale_table(figures):
    """The latest figures of each grain (packed or lattice) and size of bench/scale.sh, with each
    size's cost per ball-step against the smallest of its kind."""
    with open(figures, newline="") as f:
        rows = list(csv.DictReader(f))
    latest, built = {}, {}
    for r in rows:
        latest[(r["grain"], int(r["balls"]))] = r
        if r.get("packing_cached") == "0":  # a row that built its packing knows whether it settled
            built[(r["grain"], int(r["balls"]))] = r
    out = ["| grain | balls | bonds | packing (s, cycles) | peak memory (B/ball) | ball-steps/s/core, 1 thread | cost per ball-step / smallest | bond-steps/s/core, 1 thread | ball-steps/s/core, 2 threads | history per snapshot (MB) | writing one (s) | carrying one to a later flush (s) | measured |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for grain in ("packed", "lattice"):
        sizes = sorted(n for g, n in latest if g == grain)
        if not sizes:
            continue
        base = float(latest[(grain, sizes[0])]["ball_steps_per_s_per_core_1t"])
        for n in sizes:
            r = latest[(grain, n)]
            rate = float(r["ball_steps_per_s_per_core_1t"])
            # -1: a cached packing, whose settling the row that built it recorded.
            flag = r.get("packing_settled", "")
            if flag == "-1":
                flag = built.get((grain, n), {}).get("packing_settled", "")
            settled = {"1": "", "0": ", not settled"}.get(flag, "")
            carry = f"{max(0.0, float(r['snapshot_carry_s'])):.3f}" if r.get("snapshot_carry_s") else "-"
            packing = f"{float(r['packing_s']):.1f} s, {int(r['packing_cycles']):,}{settled}" if grain == "packed" else "-"
            out.append(f"| {grain} | {n:,} | {int(r['bonds']):,} | {packing} | {float(r['peak_rss_bytes_per_ball']):.0f} | "
                       f"{rate / 1e6:.2f} M | {base / rate:.2f} | {float(r['bond_steps_per_s_per_core_1t']) / 1e6:.1f} M | "
                       f"{float(r['ball_steps_per_s_per_core_2t']) / 1e6:.2f} M | {float(r['history_bytes_per_snapshot']) / 1e6:.2f} | "
                       f"{max(0.0, float(r['snapshot_write_s'])):.3f} | {carry} | {r['date']}, {r['commit']} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["study", "friction", "peer", "criteria", "modes", "perf", "seeds", "cluster", "scale"])
    ap.add_argument("source")
    ap.add_argument("--study", help="friction: the study's results.csv, for the mu = 0.5 rows")
    ap.add_argument("--runs", help="seeds: the study's results.csv, for how the runs ended")
    ap.add_argument("--into")
    ap.add_argument("--marker")
    a = ap.parse_args()
    table = {"study": lambda: study_table(a.source),
             "friction": lambda: friction_table(a.source, a.study),
             "peer": lambda: peer_table(a.source),
             "criteria": lambda: criteria_table(a.source),
             "modes": lambda: modes_table(a.source),
             "perf": lambda: perf_table(a.source),
             "seeds": lambda: seeds_table(a.source, a.runs),
             "cluster": lambda: cluster_table(a.source),
             "scale": lambda: scale_table(a.source)}[a.kind]()
    if not a.into:
        print(table)
        return
    text = open(a.into).read()
    begin, end = f"<!-- {a.marker}:begin -->", f"<!-- {a.marker}:end -->"
    if begin not in text or end not in text:
        sys.exit(f"{a.into}: no {begin} ... {end} block to replace")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    open(a.into, "w").write(head + begin + "\n" + table + "\n" + end + tail)
    print(f"{a.into}: {a.marker} table replaced ({table.count(chr(10)) - 1} rows)")


if __name__ == "__main__":
    main()
