"""Benchmarks of the Python module (docs/performance.md, "Python"):

1. the overhead of a Python loop of sim.step(1) over the C++ step: the time
   per call of `for _ in range(M): sim.step(1)` less the time per step of
   one sim.step(M) (the same steps, one call);
2. the overhead of sim.step(1000): one call against 1000 steps inside a
   longer call;
3. the GIL released: two threads each stepping its own simulation against
   one thread stepping one (wall time; about 1 on two idle cores).

    scripts/python python/benchmarks/bench.py [--repeats 7]

Each figure is the median over the repeats; the machine and its load are
printed with them.
"""
import argparse
import os
import platform
import statistics
import threading
import time

import particlebox as pb


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def machine():
    model = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return f"{model}, {os.cpu_count()} cores, Python {platform.python_version()}, load average {load}"


def pair(scene):
    """Two simulations in the same state (warmed: neighbour lists built), so
    that both ways of stepping do the same work."""
    sims = [pb.Simulation(scene), pb.Simulation(scene)]
    for sim in sims:
        sim.step(200)
    return sims


def loop_overhead(scene, calls, repeats):
    per_call, per_step = [], []
    for _ in range(repeats):
        a, b = pair(scene)
        step = a.step
        per_call.append(timed(lambda: [step(1) for _ in range(calls)]) / calls)
        per_step.append(timed(lambda: b.step(calls)) / calls)
        assert a.time == b.time and (a.positions == b.positions).all()  # the same steps
    c, s = statistics.median(per_call), statistics.median(per_step)
    return c, s, statistics.median([x - y for x, y in zip(per_call, per_step)])


def long_call_overhead(scene, repeats, calls=20):
    rows = []
    for _ in range(repeats):
        a, b = pair(scene)
        split = timed(lambda: [a.step(1000) for _ in range(calls)])
        whole = timed(lambda: b.step(1000 * calls))
        rows.append((split / calls, whole / calls))
    one, many = statistics.median(r[0] for r in rows), statistics.median(r[1] for r in rows)
    return one, many, statistics.median([(x - y) / y for x, y in rows])


def two_threads(scene, steps, repeats):
    """Wall time of one simulation stepped on one thread, and of two on two
    threads; and how much of the time the two threads' step() calls overlapped
    (1: all of it; with the GIL held they could not overlap at all), and the
    two threads' CPU time over that wall time (2 on two free cores)."""
    ones, twos, overlaps, parallel = [], [], [], []
    for _ in range(repeats):
        a = pb.Simulation(scene)
        one = timed(lambda: a.step(steps))
        sims = [pb.Simulation(scene), pb.Simulation(scene)]
        spans = [None, None]

        cpu = [0.0, 0.0]

        def work(k):
            t0, c0 = time.perf_counter(), time.thread_time()
            sims[k].step(steps)
            spans[k] = (t0, time.perf_counter())
            cpu[k] = time.thread_time() - c0

        threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two = time.perf_counter() - t0
        (a0, a1), (b0, b1) = spans
        overlaps.append(max(0.0, min(a1, b1) - max(a0, b0)) / (max(a1, b1) - min(a0, b0)))
        ones.append(one)
        twos.append(two)
        parallel.append(sum(cpu) / two)
    return (statistics.median(ones), statistics.median(twos), statistics.median(overlaps),
            statistics.median(parallel))


def main():
    ap = argparse.ArgumentParser(description="benchmarks of the particlebox Python module")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--calls", type=int, default=200000, help="step(1) calls per repeat")
    ap.add_argument("--steps", type=int, default=20000, help="steps per simulation in the two-thread case")
    args = ap.parse_args()
    print(f"machine: {machine()}")
    friction = pb.load_scene("friction")  # 35 particles: a step of about a microsecond
    c, s, d = loop_overhead(friction, args.calls, args.repeats)
    print(f"| friction (35), loop of step(1) | {c * 1e6:.3f} µs per call | {s * 1e6:.3f} µs per step in step(M) | "
          f"overhead {d * 1e6:.3f} µs per call |")
    one, many, rel = long_call_overhead(friction, args.repeats)
    print(f"| friction (35), step(1000) | {one * 1e3:.3f} ms per call | {many * 1e3:.3f} ms per 1000 steps of "
          f"step(20000) | overhead {100 * rel:+.2f} % |")
    gas = pb.load_scene("gas")  # 1000 particles
    one, two, overlap, parallel = two_threads(gas, args.steps, args.repeats)
    print(f"| gas (1000), {args.steps} steps | one simulation on one thread {one:.3f} s | two on two threads "
          f"{two:.3f} s (x {two / one:.2f}) | the two step() calls overlapped {100 * overlap:.0f} %, "
          f"CPU of the two threads / wall {parallel:.2f} |")
    print(f"machine after: {machine()}")


if __name__ == "__main__":
    main()
