"""A silo discharge measured in a loop: grains counted as they leave.

    scripts/python examples/silo_discharge.py [--short] [--out DIR]

The silo scene feeds 2000 grains in at the top; they fall through a 6 cm
orifice and are put back at the top, so the flow reaches a steady state.
Every 0.05 s of simulated time the loop reads sim.discharged; the slope of
discharged(t) once the flow is steady is the discharge rate (grains/s) that
Beverloo's law describes (docs/physics.md 10.4). Writes silo.png (the count
and the rate) and silo_frame.png (the state at the end). --short (or
PB_EXAMPLE_SHORT=1) runs 0.6 s only.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import particlebox as pb


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--short", action="store_true", default=os.environ.get("PB_EXAMPLE_SHORT") == "1")
    ap.add_argument("--out", default="out/silo-discharge")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()

    sim = pb.Simulation("silo", threads=args.threads)
    t_end, every = (0.6, 0.05) if args.short else (8.0, 0.05)
    steps = round(every / 1e-4)  # the scene's dt
    t, out = [0.0], [0]
    while sim.time < t_end - 1e-9:
        sim.step(steps)
        t.append(sim.time)
        out.append(sim.discharged)
    t, out = np.array(t), np.array(out)

    # the steady part: after the first grains reached the outlet, and past a transient
    steady = t >= max(0.5 * t[-1], t[np.argmax(out > 0)] if out.any() else t[-1])
    rate = np.polyfit(t[steady], out[steady], 1)[0] if steady.sum() >= 2 else float("nan")
    print(f"t = {t[-1]:.3g} s: {out[-1]} grains discharged, {sim.count} in the silo; "
          f"steady discharge rate {rate:.4g} grains/s (fit over t >= {t[steady][0]:.3g} s)")

    os.makedirs(args.out, exist_ok=True)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), dpi=120, sharex=True)
    a1.plot(t, out)
    if np.isfinite(rate):
        a1.plot(t[steady], out[steady][0] + rate * (t[steady] - t[steady][0]), "--",
                label=f"fit: {rate:.4g} grains/s")
        a1.legend()
    a1.set_ylabel("grains discharged")
    a1.set_title("silo: discharge through a 6 cm orifice")
    a2.plot(0.5 * (t[1:] + t[:-1]), np.diff(out) / np.diff(t))
    a2.set_ylabel("rate (grains/s)")
    a2.set_xlabel("t (s)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "silo.png"))
    plt.imsave(os.path.join(args.out, "silo_frame.png"), sim.render(480, 960, overlay="off"))
    print(f"wrote {args.out}/silo.png, silo_frame.png")


if __name__ == "__main__":
    main()
