#!/usr/bin/env python3
"""The table and build/bench/bench.json of `make bench` (docs/performance.md).

Reads the rows bench_host, bench_rules (one per IT2_SETS) and
bench_pyit2fls.py wrote in this run, adds the ratios, the cycle figures and
the fitted growth, checks the issue's targets, prints the table and writes
everything to --out. Python 3 standard library only.

    bench_report.py --out FILE [--bench-bin BIN] [--load-before "..."] JSON...
"""
import argparse
import json
import math
import os
import platform
import re
import subprocess
import sys
import time


def load_rows(paths):
    rows = []
    for p in paths:
        with open(p) as f:
            d = json.load(f)
        for r in d["rows"]:
            r["source"] = os.path.basename(os.path.dirname(p)) + "/" + os.path.basename(p)
            rows.append(r)
    return rows


def find(rows, section, name, n=None):
    for r in rows:
        if r["section"] == section and r["name"] == name and (n is None or r["n"] == n):
            return r
    return None


# The budgets for the whole-program rows (bench_system.py).
MCU_BUDGET = {"train": 40000.0, "eval": 10000.0}
MAKE_RUN_S = 2.5
PIL_SPEEDUP = 3.0
PIL_BEFORE_MS = 5.91  # docs/mcu.md: make pil over the UART alone, tree 4c1e6b3


def system_rows(rows, res, p):
    """The MCU's instructions per step, make run, make pil and the sweep."""
    mcu = {r["name"]: r for r in rows if r["section"] == "mcu"}
    wall = {r["name"]: r for r in rows if r["section"] == "wall"}
    if mcu:
        p("")
        p("Cortex-M4F control step, instructions (make size: QEMU -icount shift=0), mean [min, max]")
        for k, label in (("train", "training (choose + learn)"), ("eval", "greedy (choose, shield)")):
            r = mcu.get(k)
            if r:
                v = r["mean"] / MCU_BUDGET[k]
                p("  %-28s %8.0f [%6.0f, %6.0f]   / budget %.0f: %.2f" % (
                    label, r["mean"], r["min"], r["max"], MCU_BUDGET[k], v))
                res["targets"].append({"target": "MCU %s step mean <= %.0f instructions" % (k, MCU_BUDGET[k]),
                                       "n": k, "value": r["mean"], "limit": MCU_BUDGET[k],
                                       "met": r["mean"] <= MCU_BUDGET[k]})
    if wall:
        p("")
        p("whole programs, wall time")
    r = wall.get("make_run")
    if r:
        p("  make run (built, warm)                     %6.2f s [%5.2f, %5.2f] of %d; / %.1f s: %.2f" % (
            r["median"], r["min"], r["max"], r["reps"], MAKE_RUN_S, r["median"] / MAKE_RUN_S))
        res["targets"].append({"target": "make run <= %.1f s" % MAKE_RUN_S, "n": "warm",
                               "value": r["median"], "limit": MAKE_RUN_S,
                               "met": r["median"] <= MAKE_RUN_S})
    r = wall.get("pil")
    if r:
        speedup = PIL_BEFORE_MS / r["median"]
        p("  make pil, firmware in QEMU                 %6.2f ms per step (%d steps); host, same run %.3f ms: "
          "%.1f x the host" % (r["median"], r["steps"], r["host_ms_per_step"],
                               r["median"] / r["host_ms_per_step"]))
        p("    against %.2f ms per step before the Ethernet path (docs/mcu.md): %.1f x faster" % (
            PIL_BEFORE_MS, speedup))
        res["targets"].append({"target": "PIL >= %.0f x faster than %.2f ms/step" % (PIL_SPEEDUP, PIL_BEFORE_MS),
                               "n": "pil", "value": speedup, "limit": PIL_SPEEDUP,
                               "met": speedup >= PIL_SPEEDUP})
    r = wall.get("sweep_paper")
    if r:
        p("  make sweep (the paper's %d runs, --transport %s, 2 cores)     %6.0f s (%.2f s per run)" % (
            r["runs"], r["transport"], r["median"], r["median"] / r["runs"]))
        res["targets"].append({"target": "the paper's sweep <= %.0f s" % PAPER_SWEEP_S,
                               "n": "%d runs" % r["runs"], "value": r["median"],
                               "limit": PAPER_SWEEP_S, "met": r["median"] <= PAPER_SWEEP_S})


# The in-process loop and Gymnasium targets (bench_inproc.c, bench_gym.py).
INPROC_OVER_BOUND = 0.8
INPROC_OVER_LCM = 10.0
GYM_SINGLE = 30000.0
GYM_BATCHED = 100000.0
PAPER_SWEEP_S = 180.0


def inproc_rows(rows, res, p):
    """The in-process loop against its compute bound and the LCM loop;
    Gymnasium's steps per second."""
    ip = {r["name"]: r for r in rows if r["section"] == "inproc"}
    lcm = {r["name"]: r for r in rows if r["section"] == "loop"}.get("closed_loop_it2fnn_q_steady")
    if ip:
        p("")
        p("in-process loop (hal/inproc), IT2FNN-Q training, default map, %d frames (median [min, max])"
          % ip["loop"]["frames"])
        p("  loop, frames/s                             %8.0f [%6.0f, %6.0f]" % (
            ip["loop"]["median"], ip["loop"]["min"], ip["loop"]["max"]))
        p("  firmware step alone, ns                    %8.0f [%6.0f, %6.0f]" % (
            ip["firmware_step"]["median"], ip["firmware_step"]["min"], ip["firmware_step"]["max"]))
        p("  simulator step alone, ns                   %8.0f [%6.0f, %6.0f]" % (
            ip["sim_step"]["median"], ip["sim_step"]["min"], ip["sim_step"]["max"]))
        p("  compute bound 1 / (firmware + simulator)   %8.0f frames/s" % ip["bound"]["median"])
        v = ip["loop_over_bound"]["median"]
        p("  loop / compute bound: %.3f" % v)
        res["targets"].append({"target": "in-process loop >= %.1f x compute bound" % INPROC_OVER_BOUND,
                               "n": "inproc", "value": v, "limit": INPROC_OVER_BOUND,
                               "met": v >= INPROC_OVER_BOUND})
        if lcm:
            v = ip["loop"]["median"] / lcm["median"]
            p("  loop / LCM loop (steady): %.1f" % v)
            res["ratios"].append({"n": 0, "name": "inproc_loop/lcm_loop_steady", "median": v,
                                  "min": ip["loop"]["min"] / lcm["max"],
                                  "max": ip["loop"]["max"] / lcm["min"]})
            res["targets"].append({"target": "in-process loop >= %.0f x LCM loop" % INPROC_OVER_LCM,
                                   "n": "steady", "value": v, "limit": INPROC_OVER_LCM,
                                   "met": v >= INPROC_OVER_LCM})
    gym = {r["name"]: r for r in rows if r["section"] == "gym"}
    if gym:
        p("")
        p("Gymnasium It2Nav-v0, steps/s (median [min, max])")
        for name, label, limit in (("single", "one env, gymnasium.make", GYM_SINGLE),
                                   ("batched", "vector of %d in C, 2 threads" %
                                    gym.get("batched", {}).get("envs", 0), GYM_BATCHED)):
            r = gym.get(name)
            if r:
                p("  %-42s %8.0f [%6.0f, %6.0f]" % (label, r["median"], r["min"], r["max"]))
                res["targets"].append({"target": "Gymnasium %s >= %.0f steps/s" % (name, limit),
                                       "n": name, "value": r["median"], "limit": limit,
                                       "met": r["median"] >= limit})


def cpu_mhz():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("cpu MHz"):
                    return float(line.split(":")[1])
    except OSError:
        pass
    return None


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def perf_cycles(bench_bin, algo, steps):
    """Cycles per step from perf stat over two loop lengths (the difference
    cancels start-up), or None when perf or its cycle counter is missing."""
    out = []
    for n in (steps, 2 * steps):
        try:
            p = subprocess.run(["perf", "stat", "-x,", "-e", "cycles", "--",
                                bench_bin, "--step-loop", algo, str(n)],
                               capture_output=True, text=True, timeout=300)
        except (OSError, subprocess.TimeoutExpired):
            return None
        m = re.search(r"^([0-9.]+),[^,]*,cycles", p.stderr, re.M)
        if p.returncode != 0 or not m:
            return None
        out.append(float(m.group(1)))
    return (out[1] - out[0]) / steps


def power_fit(xs, ys):
    """Exponent b and factor a of y = a x^b, least squares in log-log."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((x - mx) ** 2 for x in lx)
    b = sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / sxx
    return b, math.exp(my - b * mx)


def linear_fit(xs, ys):
    """y = a + b x, least squares: the fixed cost a and the cost per unit b."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return my - b * mx, b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--bench-bin")
    ap.add_argument("--load-before", default="")
    ap.add_argument("json", nargs="+")
    a = ap.parse_args()
    rows = load_rows(a.json)
    load_after = open("/proc/loadavg").read().split()[:3] if os.path.exists("/proc/loadavg") else []
    mhz = cpu_mhz()
    res = {"date": time.strftime("%Y-%m-%d %H:%M:%S"),
           "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(), "cpu_mhz": mhz,
                       "loadavg_before": a.load_before.split()[:3],
                       "loadavg_after": load_after},
           "rows": rows, "ratios": [], "fits": {}, "targets": []}
    L = []
    p = L.append

    # ---- type reduction ----
    sizes = sorted({r["n"] for r in rows if r["section"] == "km"})
    p("")
    p("type reduction per interval, ns (median [min, max]); ours/textbook paired per repetition")
    p("  %4s %18s %18s %18s %18s %20s   %-17s %s" % (
        "N", "km", "ekm", "eiasc", "textbook", "pyit2fls (us)", "ours/textbook", "pyit2fls/km"))
    for n in sizes:
        cells = []
        for name in ("km", "ekm", "eiasc", "textbook"):
            r = find(rows, "km", name, n)
            cells.append("%6.1f [%4.0f,%5.0f]" % (r["median"], r["min"], r["max"]) if r else "-")
        py = find(rows, "km", "pyit2fls", n)
        km = find(rows, "km", "km", n)
        cells.append("%7.1f [%5.0f,%5.0f]" % (py["median"] / 1e3, py["min"] / 1e3, py["max"] / 1e3) if py else "-")
        rt = [find(rows, "km_ratio", m + "/textbook", n) for m in ("km", "ekm", "eiasc")]
        rts = " ".join("%.2f" % r["median"] for r in rt if r)
        pr = None
        if py and km:
            pr = {"n": n, "name": "pyit2fls/km", "median": py["median"] / km["median"],
                  "min": py["min"] / km["max"], "max": py["max"] / km["min"]}
            res["ratios"].append(pr)
        for r in rt:
            if r:
                res["ratios"].append({"n": n, "name": r["name"], "median": r["median"],
                                      "min": r["min"], "max": r["max"]})
        p("  %4d %s   %-17s %s" % (n, " ".join("%18s" % c for c in cells[:4]) + " %20s" % cells[4],
                                    rts, "%.0f [%.0f, %.0f]" % (pr["median"], pr["min"], pr["max"]) if pr else "-"))
        if py:
            p("       pyit2fls agrees with our KM: worst rel. err. %.2g (tol %g)" % (
                py["worst_rel_err_vs_km"], py["tol"])) if not py["agree"] else None
    for n in sizes:
        r = find(rows, "km_ratio", "km/textbook", n)
        if r and 2 <= n <= 16:
            res["targets"].append({"target": "exact KM no slower than textbook float32 KM", "n": n,
                                   "value": r["median"], "limit": 1.0, "met": r["median"] <= 1.0})
    py3, km3 = find(rows, "km", "pyit2fls", 3), find(rows, "km", "km", 3)
    if py3 and km3:
        v = py3["median"] / km3["median"]
        res["targets"].append({"target": "exact KM >= 2000 x PyIT2FLS KM_algorithm", "n": 3,
                               "value": v, "limit": 2000.0, "met": v >= 2000.0})
    agree = [r for r in rows if r["name"] == "pyit2fls"]
    if agree:
        p("  PyIT2FLS agrees with our exact KM on every case of every N: %s (worst rel. err. %.2g, tol %g)" % (
            "yes" if all(r["agree"] for r in agree) else "NO",
            max(r["worst_rel_err_vs_km"] for r in agree), agree[0]["tol"]))
    tb = [r for r in rows if r["section"] == "km" and r["name"] == "textbook"]
    if tb:
        p("  textbook and EKM/EIASC against our KM: worst rel. err. %.2g" % max(r["worst_rel_err_vs_km"] for r in tb))

    # ---- network pass ----
    net = [r for r in rows if r["section"] in ("km_net", "km_net_fresh")]
    if net:
        p("")
        p("type reduction of one forward pass (81 rules x 5 outputs, network firing), ns")
        for name in ("km", "ekm", "eiasc"):
            k, f = find(rows, "km_net", name), find(rows, "km_net_fresh", name)
            p("  %-6s kept order %7.0f [%6.0f, %6.0f]   sorted afresh %7.0f [%6.0f, %6.0f]" % (
                name, k["median"], k["min"], k["max"], f["median"], f["min"], f["max"]))

    # ---- control step ----
    steps = [r for r in rows if r["section"] == "step"]
    if steps:
        p("")
        source = None
        for r in steps:
            cyc = perf_cycles(a.bench_bin, r["name"], 2000 if r["name"] != "fnn-q" else 200) if a.bench_bin else None
            if cyc is not None:
                r["cycles"], r["cycles_source"] = cyc, "perf stat -e cycles"
            elif mhz:
                r["cycles"], r["cycles_source"] = r["median"] * mhz / 1e3, "clock estimate: ns x cpu MHz (/proc/cpuinfo)"
            if "cycles" in r:
                source = r["cycles_source"]
                r["cycles_per_flop"] = r["cycles"] / r["flops"]
                res["targets"].append({"target": "cycles per step <= 3 x flops", "n": r["name"],
                                       "value": r["cycles_per_flop"], "limit": 3.0,
                                       "met": r["cycles_per_flop"] <= 3.0})
        p("one control step (forward at x + update at the previous x); cycles: %s%s" % (
            source or "none", " at %.0f MHz" % mhz if source and source.startswith("clock") else ""))
        p("  %-9s %22s %9s %10s %9s %11s" % ("agent", "ns per step", "flops", "ns/flop", "cycles", "cycles/flop"))
        for r in steps:
            p("  %-9s %8.0f [%6.0f, %6.0f] %9.0f %10.3f %9.0f %11.2f" % (
                r["name"], r["median"], r["min"], r["max"], r["flops"], r["ns_per_flop"],
                r.get("cycles", float("nan")), r.get("cycles_per_flop", float("nan"))))

    # ---- scaling ----
    rules = sorted([r for r in rows if r["section"] == "rules"], key=lambda r: r["n"])
    if len(rules) >= 2:
        xs, ys = [r["n"] for r in rules], [r["median"] for r in rules]
        b, c = power_fit(xs, ys)
        bf, _ = power_fit(xs, [r["flops"] for r in rules])
        res["fits"]["rules"] = {"model": "ns = a * rules^b", "b": b, "a": c, "flops_b": bf}
        p("")
        p("IT2FNN-Q step against the rule count (build/bench/sets<n>/, -DIT2_SETS=n)")
        for r in rules:
            p("  %4d rules %9.0f ns [%7.0f, %7.0f] %8.0f flops %7.3f ns/flop" % (
                r["n"], r["median"], r["min"], r["max"], r["flops"], r["ns_per_flop"]))
        p("  fit ns = %.3g * rules^%.3f (flops grow as rules^%.3f)" % (c, b, bf))
    beams = sorted([r for r in rows if r["section"] == "beams"], key=lambda r: r["n"])
    if len(beams) >= 2:
        xs, ys = [r["n"] for r in beams], [r["median"] for r in beams]
        b, c = power_fit(xs, ys)
        a0, a1 = linear_fit(xs, ys)
        res["fits"]["beams"] = {"model": "ns = a * beams^b", "b": b, "a": c,
                                "linear_fixed_ns": a0, "linear_ns_per_beam": a1}
        p("")
        p("state from a scan against the beam count (copy of it2_state_from_scan; HAL_BEAMS is fixed)")
        for r in beams:
            p("  %4d beams %7.1f ns [%6.1f, %6.1f]" % (r["n"], r["median"], r["min"], r["max"]))
        p("  fit ns = %.3g * beams^%.3f; linear %.1f ns + %.3f ns per beam" % (c, b, a0, a1))

    auth = {r["name"]: r for r in rows if r["section"] == "auth"}
    if auth:
        p("")
        p("message authentication, one %d-byte frame (bench_tag: hal/host's hal_host_seal), "
          "ns (median [min, max])" % auth["seal_tag_and_crc"]["bytes"])
        for k, what in (("seal_tag_and_crc", "tag (HMAC-SHA-256) and CRC"),
                        ("seal_crc_only", "CRC alone (--insecure)")):
            r = auth.get(k)
            if r:
                p("  %-42s %8.0f [%6.0f, %6.0f]" % (what, r["median"], r["min"], r["max"]))
        tag, crc = auth.get("seal_tag_and_crc"), auth.get("seal_crc_only")
        if tag and crc:
            # Five tags made or checked per control step (docs/reliability.md).
            v = 5 * (tag["median"] - crc["median"]) / 1000.0
            p("  five tags per control step: %.1f us" % v)
            res["ratios"].append({"n": 0, "name": "auth_tags_per_step_us", "median": v,
                                  "min": 5 * (tag["min"] - crc["max"]) / 1000.0,
                                  "max": 5 * (tag["max"] - crc["min"]) / 1000.0})

    loops = {r["name"]: r for r in rows if r["section"] == "loop"}
    if loops:
        p("")
        p("loop rates, per second of wall time (median [min, max])")
        names = {"lcm_pingpong": "bare LCM ping-pong, round trips",
                 "sim_trivial_responder": "it2sim + trivial responder, steps",
                 "closed_loop_it2fnn_q": "it2sim + it2nav (IT2FNN-Q), frames",
                 "closed_loop_it2fnn_q_steady": "the same, start and end left out, frames"}
        kinds = ("sim_trivial_responder", "closed_loop_it2fnn_q", "closed_loop_it2fnn_q_steady")
        for k in ("lcm_pingpong",) + kinds:
            r = loops.get(k)
            if r:
                p("  %-42s %8.0f [%6.0f, %6.0f]" % (names[k], r["median"], r["min"], r["max"]))
        pp = loops.get("lcm_pingpong")
        for k in kinds:
            r = loops.get(k)
            if pp and r:
                v = r["median"] / pp["median"]
                res["ratios"].append({"n": 0, "name": k + "/lcm_pingpong", "median": v,
                                      "min": r["min"] / pp["max"], "max": r["max"] / pp["min"]})
                p("  %s / ping-pong: %.2f" % (names[k].rsplit(",", 1)[0], v))
        st = loops.get("closed_loop_it2fnn_q_steady")
        if pp and st:
            v = st["median"] / pp["median"]
            res["targets"].append({"target": "closed loop >= 0.9 x bare LCM ping-pong", "n": "steady",
                                   "value": v, "limit": 0.9, "met": v >= 0.9})
    inproc_rows(rows, res, p)
    system_rows(rows, res, p)
    if res["targets"]:
        p("")
        p("targets")
        for t in res["targets"]:
            p("  %-46s %-9s %9.2f (limit %g)  %s" % (t["target"], t["n"], t["value"], t["limit"],
                                                      "met" if t["met"] else "MISSED"))
    m = res["machine"]
    p("")
    p("machine: %s, %s CPUs, %s MHz; load average before %s, after %s" % (
        m["cpu"], m["cpus"], m["cpu_mhz"], " ".join(m["loadavg_before"]) or "?",
        " ".join(m["loadavg_after"]) or "?"))
    print("\n".join(L))
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)
    print("wrote %s" % a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
