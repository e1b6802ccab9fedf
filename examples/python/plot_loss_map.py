#!/usr/bin/python3
"""A fallen object's sound, its loss map and its belief, plotted with matplotlib.

    PYTHONPATH=build/release/python examples/python/plot_loss_map.py [--family study --seed 21 --out loss_map.png]
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")  # files, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import daf  # noqa: E402
import daf.model  # noqa: E402
import daf.sim  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="study")
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--model", default=f"{daf.SOURCE_DIR}/models/daf")
    ap.add_argument("--out", default="loss_map.png")
    a = ap.parse_args()

    clip, meta = daf.sim.impact(a.family, a.seed)  # the sound at the agent's ears, and the truth
    agent = meta["agent"]
    pose = (agent["x"], agent["y"], agent["yaw"])
    model = daf.model.Model(a.model)
    out = model.analyse(clip, pose=pose)
    print(f"{meta['category_name']} in {meta['room']['id']}: the DAF hears a {out['inference']['category']}"
          f" ({out['inference']['material']}); belief point {out['belief']['point_ego']} m ego,"
          f" truth {tuple(meta['egocentric_position'])} m ego")

    half = out["belief"]["resolution"] * out["belief"]["probability"].shape[0] / 2
    extent = (-half, half, -half, half)  # egocentric: x forward (columns), y left (rows)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, (title, image) in zip(axes, (("loss map (MSE)", out["loss_map"]["values"]),
                                         ("belief P(cell)", out["belief"]["probability"]))):
        shown = ax.imshow(image, origin="lower", extent=extent, cmap="viridis")
        ax.plot(*meta["egocentric_position"], "r*", markersize=14, label="truth")
        ax.plot(*out["belief"]["point_ego"], "wx", markersize=10, label="belief point")
        ax.plot(0, 0, "w^", label="agent (facing +x)")
        ax.set(title=title, xlabel="forward (m)", ylabel="left (m)")
        fig.colorbar(shown, ax=ax, shrink=0.8)
    axes[0].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print(f"{a.out}: written")


if __name__ == "__main__":
    main()
