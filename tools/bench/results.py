#!/usr/bin/env python3
"""make bench: one record of Keel's performance against floors and peers measured in the
same run, written to build/bench/results.json and printed as a table.

Every figure has a floor (the least work it could cost: a byte-swapping copy, the model's
arithmetic, a plain loop, a raw AES-CMAC) or a peer (cyclictest from rt-tests, Cyclone's
ddsperf, the same run unlocked), and its ratio to it. CPU time is used where wall time is
noise; Google Benchmark figures are medians of several repetitions; the live figures come
from keel run and cyclictest running side by side at the same rate, at the same time.

    results.py BIN_DIR OUT.json [--seconds S] [--readme README.md]
KEEL_BENCH_SECONDS (default 30) is the length of each live run here; the DDS lateness
figure (dds_lateness_ratio_vs_cyclictest, dds_emit_max_us) comes from
tools/bench/dds_rt_bench.sh (60 s, KEEL_DDS_RT_SECONDS), which run_all.sh runs first.
"""
import json, os, re, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git_rev():
    try:
        rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short=12", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except OSError:
        return "unknown"


def loadavg():
    return [float(x) for x in open("/proc/loadavg").read().split()[:3]]


def gbench(bin_dir, filt, reps=5):
    """Medians (ns, CPU time) and counters of keel-bench cases matching filt."""
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([os.path.join(bin_dir, "keel-bench"), f"--benchmark_filter={filt}",
                        f"--benchmark_repetitions={reps}", "--benchmark_report_aggregates_only=true",
                        "--benchmark_min_time=0.1", f"--benchmark_out={out.name}",
                        "--benchmark_out_format=json"], cwd=ROOT, stdout=subprocess.DEVNULL, check=True)
        d = json.load(open(out.name))
    scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}
    res = {}
    for b in d["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        res[name] = dict(b, cpu_ns=b["cpu_time"] * scale[b["time_unit"]])
    return res


def thread_cpu_ns(pid):
    total = 0
    try:
        for tid in os.listdir(f"/proc/{pid}/task"):
            try:
                total += int(open(f"/proc/{pid}/task/{tid}/schedstat").read().split()[0])
            except (FileNotFoundError, ProcessLookupError):
                pass
    except FileNotFoundError:
        pass
    return total


def cyclictest_hist(text):
    """{mean, p50, p99, max, samples} (us) from cyclictest -h output (1 us bins); None if empty.
    Also used by dds_rt_bench.sh."""
    hist = {}
    for line in text.splitlines():
        m = re.match(r"^(\d+)\s+(\d+)\s*$", line)
        if m:
            hist[int(m.group(1))] = hist.get(int(m.group(1)), 0) + int(m.group(2))
    n = sum(hist.values())
    if n == 0:
        return None
    def q(f):
        acc = 0
        for k in sorted(hist):
            acc += hist[k]
            if acc >= f * n:
                return k
        return max(hist)
    m = re.search(r"# Max Latencies:\s+(\d+)", text)
    return {"mean": sum(k * v for k, v in hist.items()) / n, "p50": q(0.5), "p99": q(0.99),
            "max": int(m.group(1)) if m else max(hist), "samples": n}


def keel_p99_us(summary):
    """Upper bound of the lateness bucket holding the 99th percentile (1-2-5 buckets)."""
    rows = summary.get("lateness_histogram", [])
    n = sum(r["ticks"] for r in rows)
    acc = 0
    for r in rows:
        acc += r["ticks"]
        if acc >= 0.99 * n:
            m = re.match(r"[<>=]+(\d+)us", r["bucket"])
            return float(m.group(1)) if m else None
    return None


def bucket_bound(us):
    for b in (10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000, 100000, 200000, 500000):
        if us < b:
            return float(b)
    return 500000.0


def live_pair(bin_dir, rate_hz, seconds, extra=()):
    """keel run and cyclictest at the same rate, side by side; CPU of each over the middle of
    the run, keel's summary, cyclictest's latency histogram."""
    interval_us = int(round(1e6 / rate_hz))
    keel = subprocess.Popen([os.path.join(bin_dir, "keel"), "run", "--rate", str(rate_hz), "--duration",
                             str(seconds), "--quiet", *extra], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    cyc = subprocess.Popen(["cyclictest", "-t1", "-p50", "-m", "-q", f"-i{interval_us}", f"-D{seconds + 1}",
                            "-h", "100000"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    settle = min(3.0, seconds / 4)
    time.sleep(settle)
    t0, k0, c0 = time.monotonic(), thread_cpu_ns(keel.pid), thread_cpu_ns(cyc.pid)
    time.sleep(max(1.0, seconds - 2 * settle))
    t1, k1, c1 = time.monotonic(), thread_cpu_ns(keel.pid), thread_cpu_ns(cyc.pid)
    kout, _ = keel.communicate()
    cout, _ = cyc.communicate()
    summary = json.loads(kout.strip().splitlines()[-1]) if kout.strip() else {}
    dt = t1 - t0
    return {"keel_cpu_pct": 100.0 * (k1 - k0) / 1e9 / dt, "cyclictest_cpu_pct": 100.0 * (c1 - c0) / 1e9 / dt,
            "summary": summary, "cyclictest": cyclictest_hist(cout)}


def cpu_of(cmd):
    """(user+sys CPU seconds, wall seconds, stdout) of a child process."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    return ru.ru_utime + ru.ru_stime, time.monotonic() - t0, out


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if xs else None


def main():
    args = sys.argv[1:]
    bin_dir, out_path = args[0], args[1]
    readme = None
    if "--readme" in args:
        readme = args[args.index("--readme") + 1]
    seconds = int(os.environ.get("KEEL_BENCH_SECONDS", "30"))
    results = {}
    load_before = loadavg()

    def put(key, value, unit, floor_name, floor_value, ratio, target=None, note=""):
        results[key] = {"value": round(value, 3) if value is not None else None, "unit": unit,
                        "floor": {"name": floor_name, "value": round(floor_value, 3) if floor_value else floor_value},
                        "ratio": round(ratio, 3) if ratio is not None else None, "target": target,
                        "loadavg": loadavg(), "note": note}

    # --- Google Benchmark cases and their floors (CPU time, medians of 5) ---------------------
    g = gbench(bin_dir, "BM_Floor|BM_DynamicsSsnRk4Step$|BM_DisEntityState|BM_DisDeadReckon10kEntitiesPerTick/4|"
                        "BM_CanDecodeAuthPerFrame|BM_Weapons32InFlightTick|BM_DdsEmitPaced/1|BM_DdsEmitPacedAnyCpu/1|BM_DdsFloorRingCopyPerTick")
    def ns(name):
        return g[name]["cpu_ns"] if name in g else None
    swap = ns("BM_FloorByteSwapCopy144")
    for key, case in (("dis_es_encode_ns", "BM_DisEntityStateEncode"), ("dis_es_decode_ns", "BM_DisEntityStateDecode")):
        v = ns(case)
        put(key, v, "ns", "byte-swapping copy of 144 bytes", swap, v / swap if v and swap else None, "<= 3")
    v, f = ns("BM_DynamicsSsnRk4Step"), ns("BM_FloorModelArithmetic")
    put("dynamics_step_ns", v, "ns", "the model's arithmetic alone (4 x M^-1 forces)", f, v / f if v and f else None)
    v, f = ns("BM_DisDeadReckon10kEntitiesPerTick/4/iterations:1") or ns("BM_DisDeadReckon10kEntitiesPerTick/4"), \
        ns("BM_FloorPlainLoop10k")
    put("dr_10k_us", v / 1e3 if v else None, "us", "plain loop over the same 10,000 arrays",
        f / 1e3 if f else None, v / f if v and f else None, "<= 3")
    v = ns("BM_Weapons32InFlightTick")
    allocs = g.get("BM_Weapons32InFlightTick", {}).get("allocs_per_tick")
    put("weapons_32_in_flight_tick_us", v / 1e3 if v else None, "us CPU per tick", "the 50 Hz tick budget (20 ms)",
        20000.0, (v / 1e3) / 20000.0 if v else None, "<= 0.05",
        note=f"one weapons step with 32 weapons in flight against 16 contacts; allocs per tick {allocs}")
    # The kernel thread's share of DDS per tick (issue 16 item 4): Bridge::emit paced at real
    # deadlines with dds-pub released as in keel run, 1,000 remotes, on the thread CPU clock
    # (manual time: real_time here).
    emit = next((b for n, b in g.items() if n.startswith("BM_DdsEmitPaced/1")), None)
    ring = next((b for n, b in g.items() if n.startswith("BM_DdsFloorRingCopyPerTick")), None)
    anycpu = next((b for n, b in g.items() if n.startswith("BM_DdsEmitPacedAnyCpu/1")), None)
    if emit and ring:
        e_us, r_us = emit["real_time"] / 1e3, ring["real_time"] / 1e3  # manual time is in ns
        any_us = f"{anycpu['real_time'] / 1e3:.2f}" if anycpu else "not run"
        put("dds_emit_kernel_us", e_us, "us kernel-thread CPU per tick (VehicleState + 64 remotes)",
            "copying the same samples into rings", r_us, e_us / r_us, "<= 1.5",
            note=f"paced at real 2 ms deadlines, SCHED_FIFO {emit.get('fifo')}; dds-pub released by the deadline "
                 f"{emit.get('released_per_tick')} / woken by emit {emit.get('wakes_per_tick')} per tick "
                 f"(publisher_cpu = kernel; with \"any\", a wake every tick: "
                 f"{any_us} us); both include two thread CPU clock reads")
    can = g.get("BM_CanDecodeAuthPerFrame/iterations:2000") or next(
        (b for n, b in g.items() if n.startswith("BM_CanDecodeAuthPerFrame")), None)
    cmac = ns("BM_FloorAesCmac16")
    if can:
        fps = can.get("items_per_second")
        put("can_ingest_fps", fps, "frames/s (one core)", "raw AES-128-CMAC per second (OpenSSL)",
            1e9 / cmac if cmac else None, (1e9 / cmac) / fps if cmac and fps else None,
            note="ratio: CMACs per second / frames ingested per second (>= 1: the MAC is part of the cost)")

    # --- batch: simulated seconds per CPU second, SSN at 10 Hz (5 runs, median) ---------------
    # The whole process's CPU (user + system: start-up included, as a user's batch pays it)
    # over 10 simulated hours, long enough that start-up is a few per cent and the figure is
    # the run's; the kernel thread's own CPU per tick and start-up are in the note.
    sim_s = 36000
    runs = []
    for _ in range(5):
        cpu, wall, out = cpu_of([os.path.join(bin_dir, "keel"), "batch", "--rate", "10", "--duration", str(sim_s),
                                 "--quiet"])
        summ = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
        runs.append((cpu, wall, summ.get("kernel_cpu_per_tick_us"), summ.get("startup_ms")))
    cpu = median([r[0] for r in runs])
    step = ns("BM_DynamicsSsnRk4Step")
    ceiling = 1e9 / (10 * step) if step else None  # the RTF the dynamics alone would allow
    per_tick = median([r[2] for r in runs if r[2] is not None])
    put("batch_rtf", sim_s / cpu, "simulated s per CPU s", "dynamics alone (1 / (10 Hz x RK4 step))", ceiling,
        ceiling / (sim_s / cpu) if ceiling else None, ">= 20000",
        note=f"median of 5 runs of {sim_s} s (process CPU, start-up included; spread "
             f"{min(r[0] for r in runs):.3f}-{max(r[0] for r in runs):.3f} s); wall {median([r[1] for r in runs]):.2f} s; "
             f"kernel thread {per_tick} us CPU per tick; start-up {median([r[3] or 0 for r in runs])} ms")

    # --- live: keel run (DDS and DIS on, the default) beside cyclictest, 50 Hz and 1 kHz -------
    live50 = live_pair(bin_dir, 50, seconds)
    live1k = live_pair(bin_dir, 1000, max(10, seconds // 2))
    for tag, lv, rate in (("50hz", live50, 50), ("1khz", live1k, 1000)):
        s, c = lv["summary"], lv["cyclictest"]
        if s and c:
            mean_c, p99_c, max_c = c["mean"], c["p99"], c["max"]
            put(f"wakeup_latency_ratio_vs_cyclictest_{tag}", s["mean_lateness_us"] / mean_c if mean_c else None, "x",
                f"cyclictest -i {int(1e6 / rate)} mean {mean_c:.1f} us", mean_c,
                s["mean_lateness_us"] / mean_c if mean_c else None, "<= 1.5",
                note=f"keel mean {s['mean_lateness_us']} us, p99 < {keel_p99_us(s)} us, max {s['max_lateness_us']} us; "
                     f"cyclictest p99 < {bucket_bound(p99_c):.0f} us, max {max_c} us; emit max "
                     f"{s['phase_time']['emit']['max_us']} us; {seconds if tag == '50hz' else max(10, seconds // 2)} s, DDS on")
    results["wakeup_latency_ratio_vs_cyclictest"] = dict(results.get("wakeup_latency_ratio_vs_cyclictest_50hz", {}))
    s50 = live50["summary"]
    if s50:
        idle = live50["keel_cpu_pct"]
        put("idle_cpu_ratio_vs_cyclictest", idle / live50["cyclictest_cpu_pct"], "x",
            f"cyclictest at 50 Hz: {live50['cyclictest_cpu_pct']:.3f} % of a core", live50["cyclictest_cpu_pct"],
            idle / live50["cyclictest_cpu_pct"], "<= 2", note=f"keel run at 50 Hz: {idle:.3f} % of a core")
        per_tick = s50.get("kernel_cpu_per_tick_us")
        cyc_per_wake = live50["cyclictest_cpu_pct"] / 100.0 / 50 * 1e6
        put("tick_overhead_us", per_tick, "us CPU per tick", "cyclictest's CPU per wake-up at 50 Hz", cyc_per_wake,
            per_tick / cyc_per_wake if per_tick and cyc_per_wake else None,
            note="the kernel thread's whole CPU time per tick of an idle boat (sleep and wake-up included)")
        put("startup_ms", s50.get("startup_ms"), "ms", "", None, None, "<= 50")

    # --- memory: the 50 Hz run (memory locked when permitted) beside the same run unlocked -----
    _, _, out = cpu_of([os.path.join(bin_dir, "keel"), "run", "--duration", "3", "--quiet", "--no-realtime"])
    unlocked = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
    if s50 and unlocked:
        locked = s50["realtime"]["memory_locked"]
        put("rss_mb", s50["rss_mb"], "MB", "the same run without mlockall (what it touches)", unlocked["rss_mb"],
            s50["rss_mb"] / unlocked["rss_mb"], "<= 40", note=f"memory_locked {locked}")
    # start-up floor: exec + dynamic loading + exit of the same binary
    t = []
    for _ in range(5):
        t0 = time.monotonic()
        subprocess.run([os.path.join(bin_dir, "keel"), "--help"], stdout=subprocess.DEVNULL)
        t.append((time.monotonic() - t0) * 1e3)
    if "startup_ms" in results and results["startup_ms"]["value"]:
        f = median(t)
        results["startup_ms"].update({"floor": {"name": "exec + exit of keel --help (wall)", "value": round(f, 3)},
                                      "ratio": round(results["startup_ms"]["value"] / f, 3)})

    # --- DDS latency beside ddsperf (tools/bench/dds_bench.sh: same payload, same rate) ---------
    p = subprocess.run(["bash", os.path.join(ROOT, "tools/bench/dds_bench.sh")], capture_output=True, text=True,
                       env=dict(os.environ, KEEL_BIN=os.path.abspath(bin_dir)))
    m = re.search(r"ratio keel one-way p50 / ddsperf one-way p50: ([0-9.]+)", p.stdout)
    m1 = re.search(r"keel VehicleState one-way \(emit -> take\)\s+([0-9.]+)", p.stdout)
    m2 = re.search(r"ddsperf ping/pong one-way, waitset \(baseline\)\s+([0-9.]+)", p.stdout)
    m3 = re.search(r"ddsperf ping/pong one-way, listener\s+([0-9.]+)", p.stdout)
    m4 = re.search(r"cyclone-only VehicleState one-way \(raw write\)\s+([0-9.]+)", p.stdout)
    if m and m1 and m2:
        # ddsperf's printed 50% is already round trip / 2 (ddsperf.c update_roundtrip): not halved here.
        put("dds_latency_ratio_vs_ddsperf", float(m.group(1)), "x",
            "ddsperf ping/pong one-way (its round trip / 2) in waitset mode, same payload and rate", float(m2.group(1)),
            float(m.group(1)), "<= 1.5",
            note=f"keel one-way p50 {m1.group(1)} us (one hop more than ddsperf waitset: kernel thread -> dds-pub)"
                 + (f"; ddsperf listener one-way {float(m3.group(1)):.1f} us" if m3 else "")
                 + (f"; Cyclone-only one-way of Keel's stream (pub --raw) {float(m4.group(1)):.1f} us" if m4 else ""))
    else:
        put("dds_latency_ratio_vs_ddsperf", None, "x", "ddsperf", None, None, "<= 1.5",
            note="dds_bench.sh gave no figures: " + p.stdout[-200:].replace("\n", " "))

    # --- DDS on, 60 s: lateness beside cyclictest, emit with and without DDS (dds_rt_bench.sh,
    # run before this by run_all.sh) -------------------------------------------------------
    dpath = os.path.join(os.path.dirname(out_path), "dds_rt.json")
    try:
        results.update(json.load(open(dpath)))
    except (OSError, ValueError) as e:
        put("dds_lateness_ratio_vs_cyclictest", None, "x", "cyclictest p99 (same time)", None, None, "<= 1.5",
            note=f"{dpath}: {e}")

    # --- keel-render frame time (tools/bench/render_bench.sh ran before this, same run) ------
    rpath = os.path.join(os.path.dirname(out_path), "render_fps.json")
    try:
        results.update(json.load(open(rpath)))
    except (OSError, ValueError) as e:
        put("render_fps", None, "frames/s", "clear-only frames", None, None, ">= 20",
            note=f"{rpath}: {e}")

    record = {"git_revision": git_rev(), "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
              "machine": machine(), "loadavg_start": load_before, "loadavg_end": loadavg(),
              "cpus": os.cpu_count(), "live_seconds": seconds, "results": results}
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    with open(out_path, "w") as f:
        json.dump(record, f, indent=1)
    print(table(record))
    print(f"\nwritten: {out_path}")
    if readme:
        update_readme(readme, record)


def machine():
    model = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.uname().sysname} {os.uname().release} {os.uname().machine}, {model}"


def table(record):
    lines = [f"Keel {record['git_revision']}, {record.get('date_utc', '?')} UTC, {record.get('machine', '?')}, "
             f"{record['cpus']} CPUs, load average "
             f"{record['loadavg_start'][0]:.2f} -> {record['loadavg_end'][0]:.2f}", "",
             "| figure | value | unit | floor or peer (same run) | floor | ratio | target |",
             "|---|---:|---|---|---:|---:|---|"]
    for k, r in record["results"].items():
        if k == "wakeup_latency_ratio_vs_cyclictest":
            continue
        fl = r["floor"]
        fmt = lambda x: "-" if x is None else (f"{x:.3g}" if abs(x) < 1000 else f"{x:,.0f}")
        lines.append(f"| `{k}` | {fmt(r['value'])} | {r['unit']} | {fl['name']} | {fmt(fl['value'])} | "
                     f"{fmt(r['ratio'])} | {r.get('target') or ''} |")
    return "\n".join(lines)


def update_readme(path, record):
    text = open(path).read()
    begin, end = "<!-- bench:begin (tools/bench/results.py writes this table) -->", "<!-- bench:end -->"
    if begin not in text or end not in text:
        print(f"{path}: no bench markers, table not written")
        return
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    open(path, "w").write(head + begin + "\n" + table(record) + "\n" + end + tail)
    print(f"table written into {path}")


if __name__ == "__main__":
    main()
