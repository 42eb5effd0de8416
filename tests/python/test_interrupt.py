"""Ctrl-C and threads: long calls release the GIL and stop on SIGINT at a
step boundary with KeyboardInterrupt."""
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

from conftest import python_env

import particlebox as pb

CHILD = textwrap.dedent("""
    import sys, time
    import particlebox as pb
    what = sys.argv[1]
    sim = pb.Simulation("silo")
    print("ready", flush=True)
    t0 = time.monotonic()
    try:
        if what == "step":
            sim.step(10**9)              # hours of stepping
        elif what == "run":
            sim.run(t=1e6)
        elif what == "pb.run":
            pb.run("silo", out=sys.argv[2], overrides={"run.t_max": 1e5}, threads=1)
        else:
            pb.sweep("friction", seeds=8, overrides={"run.t_max": 1e5, "run.stop_at_ubar": 0.0}, jobs=2)
    except KeyboardInterrupt:
        if what == "pb.run":  # the run stopped at a step boundary and can be resumed
            import os
            print("checkpoint" if os.path.exists(os.path.join(sys.argv[2], "checkpoint.txt")) else "none")
        print(f"interrupted after {time.monotonic() - t0:.3f} s at t = {sim.time} s, step {sim.steps}", flush=True)
        sys.exit(3)
    sys.exit(0)
""")


@pytest.mark.parametrize("what", ["step", "run", "sweep", "pb.run"])
def test_sigint_raises_keyboard_interrupt(what, tmp_path):
    p = subprocess.Popen([sys.executable, "-c", CHILD, what, str(tmp_path / "run")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=python_env())
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(0.5)  # well inside the long call
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
        latency = time.monotonic() - sent
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 3, f"exit {p.returncode}\n{out}\n{err}"
    assert "interrupted after" in out
    if what == "pb.run":
        assert out.startswith("checkpoint"), out
    # a silo step (2000 grains) takes ~0.2 ms and the handlers are asked every 2 ms; a
    # sweep's runs stop at their next step: 2 s is the margin of a loaded machine
    assert latency < 2.0, out


def test_step_releases_the_gil():
    """While one thread is inside a long step(n), another runs Python."""
    sim = pb.Simulation("silo")
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    started = time.monotonic()
    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)  # the counter is running
    begin = time.monotonic()
    sim.step(3000)  # ~0.1 s (the silo still filling): 10 ticks need 0.01 s
    end = time.monotonic()
    done.set()
    t.join()
    inside = [x for x in ticks if begin < x < end]
    # with the GIL held the other thread could not tick at all during the call
    assert end - begin > 0.05 and len(inside) >= 10, (end - begin, len(inside), started)


def test_one_simulation_in_two_threads_is_refused():
    """A second thread's step is refused while the first is inside one. The
    first keeps stepping until told to stop, so the test does not depend on how
    long a step takes (an early silo of few grains steps in microseconds)."""
    sim = pb.Simulation("silo")
    stop = threading.Event()

    def keep_stepping():
        while not stop.is_set():
            try:
                sim.step(200)
            except RuntimeError:  # the main thread's step(1) was inside: go on
                pass

    a = threading.Thread(target=keep_stepping)
    a.start()
    refused = None
    try:
        deadline = time.monotonic() + 10.0
        while refused is None and time.monotonic() < deadline:
            try:
                sim.step(1)  # succeeds only if it fell between two of the other's calls
            except RuntimeError as e:
                refused = str(e)
    finally:
        stop.set()
        a.join()
    assert refused is not None and "busy in another thread" in refused, refused
