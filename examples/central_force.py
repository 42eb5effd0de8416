"""A custom force from Python: a harmonic trap pulling every particle to the
centre of the box, applied between steps.

    scripts/python examples/central_force.py [--short] [--out DIR]

After each step of the friction scene (35 spheres, no gravity) the
velocities get the kick dv = -w^2 (x - c) dt, through sim.set_velocities:
the simulation drifts and collides, Python adds the force. The particles,
losing energy in collisions, settle into a cluster at the centre; the figure
(trap.png) shows their rms distance from it and the kinetic energy, and
trap_frame.png the final state. --short (or PB_EXAMPLE_SHORT=1) runs briefly.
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
    ap.add_argument("--out", default="out/central-force")
    args = ap.parse_args()

    sim = pb.Simulation("friction")
    box = 0.8  # m, the friction scene's square box
    centre = np.array([box / 2, box / 2])
    dt = 1e-4  # s, the scene's integrator.dt
    period = 4.0  # s, of the trap's oscillation
    w2 = (2 * np.pi / period) ** 2
    t_end = 2.0 if args.short else 40.0

    x = sim.positions  # views: they follow the steps, no copies
    v = sim.velocities
    times, rms, energy = [], [], []
    while sim.time < t_end - 0.5 * dt:
        sim.step(1)
        sim.set_velocities(v - w2 * (x - centre) * dt)  # the trap's kick
        if sim.steps % 500 == 0:
            times.append(sim.time)
            rms.append(float(np.sqrt(np.mean(np.sum((x - centre) ** 2, axis=1)))))
            energy.append(sim.kinetic_energy)

    os.makedirs(args.out, exist_ok=True)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), dpi=120, sharex=True)
    a1.plot(times, rms)
    a1.set_ylabel("rms distance from centre (m)")
    a1.set_title(f"harmonic trap from Python (period {period:g} s) on the friction scene")
    a2.semilogy(times, energy)
    a2.set_ylabel("kinetic energy (J)")
    a2.set_xlabel("t (s)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "trap.png"))
    plt.imsave(os.path.join(args.out, "trap_frame.png"), sim.render(640, 480))
    print(f"t = {sim.time:.3g} s: rms distance {rms[-1]:.3g} m (from {rms[0]:.3g}), KE {energy[-1]:.3g} J; "
          f"wrote {args.out}/trap.png, trap_frame.png")


if __name__ == "__main__":
    main()
