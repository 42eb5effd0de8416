"""A tau study: how the cooling time tau depends on the restitution
coefficient e, over several seeds, with pandas and matplotlib.

    scripts/python examples/tau_study.py [--short] [--out DIR]

pb.sweep runs every (e, seed) pair on the cores with the GIL released and
returns one dict per run; pandas groups them; the figure (tau_vs_e.png) shows
the mean tau with its standard error. --short (or PB_EXAMPLE_SHORT=1) runs a
small version, as the test suite does.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import pandas as pd

import particlebox as pb


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--short", action="store_true", default=os.environ.get("PB_EXAMPLE_SHORT") == "1")
    ap.add_argument("--out", default="out/tau-study")
    args = ap.parse_args()

    if args.short:  # a few runs of a few seconds each
        values, seeds, overrides = [0.3, 0.5, 0.7], 2, {"collision.friction": 0.0}
    else:
        values, seeds, overrides = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], 8, {"collision.friction": 0.0}

    rows = pb.sweep("friction", vary={"collision.restitution": values}, seeds=seeds, overrides=overrides)
    runs = pd.DataFrame(rows)
    reached = runs[runs["complete"] & runs["tau"].notna()]
    table = reached.groupby("collision.restitution")["tau"].agg(["mean", "sem", "count"])
    print(table.to_string())

    os.makedirs(args.out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4), dpi=120)
    ax.errorbar(table.index, table["mean"], yerr=table["sem"].fillna(0.0), marker="o", capsize=3)
    ax.set_xlabel("restitution e")
    ax.set_ylabel("tau (s): first time Ubar <= 0.2")
    ax.set_title(f"friction scene, particle friction 0 (walls as given): tau against e ({seeds} seeds)", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(args.out, "tau_vs_e.png")
    fig.savefig(path)
    runs.to_csv(os.path.join(args.out, "runs.csv"), index=False)
    print(f"wrote {path} and runs.csv ({len(runs)} runs)")


if __name__ == "__main__":
    main()
