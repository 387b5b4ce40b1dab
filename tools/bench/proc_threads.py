#!/usr/bin/env python3
"""Per-thread CPU time and wake-ups of a running process, from /proc (no tracing).

    proc_threads.py [--json] [--window S] [--settle S] -- CMD...
Starts CMD, waits --settle seconds (start-up excluded), samples every thread's utime+stime
(/proc/PID/task/TID/schedstat, ns) and voluntary+involuntary context switches, waits --window seconds, samples again, and
prints per thread name: CPU %% of one core and wake-ups per second (context switches),
plus the process total, its peak RSS (VmHWM) and its RSS at the second sample. CMD keeps
running until it exits by itself; its exit status is this script's.
"""
import json, os, subprocess, sys, time

def sample(pid):
    out = {}
    try:
        tids = os.listdir(f"/proc/{pid}/task")
    except FileNotFoundError:
        return out
    for tid in tids:
        try:
            comm = open(f"/proc/{pid}/task/{tid}/comm").read().strip()
            # schedstat: time on a CPU in ns (utime+stime in /proc/.../stat are 10 ms ticks)
            ticks = int(open(f"/proc/{pid}/task/{tid}/schedstat").read().split()[0])
            sw = 0
            for line in open(f"/proc/{pid}/task/{tid}/status"):
                if line.startswith(("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")):
                    sw += int(line.split()[1])
            out[tid] = (comm, ticks, sw)
        except (FileNotFoundError, ProcessLookupError, ValueError):
            pass
    return out

def status_kb(pid, key):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except FileNotFoundError:
        pass
    return 0

def main():
    args = sys.argv[1:]
    as_json, window, settle = False, 5.0, 1.0
    while args and args[0] != "--":
        a = args.pop(0)
        if a == "--json": as_json = True
        elif a == "--window": window = float(args.pop(0))
        elif a == "--settle": settle = float(args.pop(0))
        else: sys.exit(f"proc_threads.py: unknown option {a}")
    cmd = args[1:]
    hz = 1e9  # schedstat counts nanoseconds
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(settle)
    t0, a = time.monotonic(), sample(p.pid)
    time.sleep(window)
    t1, b = time.monotonic(), sample(p.pid)
    rss_kb, hwm_kb = status_kb(p.pid, "VmRSS"), status_kb(p.pid, "VmHWM")
    rc = p.wait()
    dt = t1 - t0
    rows = {}
    for tid, (comm, ticks, sw) in b.items():
        c0, k0, s0 = a.get(tid, (comm, ticks, sw))
        r = rows.setdefault(comm, {"threads": 0, "cpu_pct": 0.0, "wakeups_per_s": 0.0})
        r["threads"] += 1
        r["cpu_pct"] += 100.0 * (ticks - k0) / hz / dt
        r["wakeups_per_s"] += (sw - s0) / dt
    total = {"cpu_pct": sum(r["cpu_pct"] for r in rows.values()),
             "wakeups_per_s": sum(r["wakeups_per_s"] for r in rows.values()),
             "rss_mb": rss_kb / 1024.0, "peak_rss_mb": hwm_kb / 1024.0, "window_s": dt, "exit": rc}
    if as_json:
        print(json.dumps({"threads": rows, "total": total}))
    else:
        for name, r in sorted(rows.items()):
            print(f"{name:16s} x{r['threads']}  cpu {r['cpu_pct']:6.2f} %  wake-ups {r['wakeups_per_s']:8.1f}/s")
        print(f"{'total':16s}     cpu {total['cpu_pct']:6.2f} %  wake-ups {total['wakeups_per_s']:8.1f}/s  "
              f"rss {total['rss_mb']:.1f} MB (peak {total['peak_rss_mb']:.1f} MB)")
    sys.exit(rc)

main()
