"""The seed's friction-aware grasp experiment (Fig. 4.10-4.11) in MuJoCo: rapid wrist rotation.

Usage::

    MUJOCO_GL=egl python benchmarks/friction_grasp.py [--materials sand wood ...] [--plots DIR]

For 100 g and 200 g boxes of each SMDRA material (MuJoCo friction: the dataset's measured mean),
the simulated RGB-D camera looks at the box and the shipped estimator answers its coefficient;
then the box is held through the rapid half-turn of :mod:`yori.grasping.rotation` by
position grasping (a fixed squeeze) and by the seed's friction-aware law with the true, the
estimated, a constant (SMDRA's training mean) and a 3x too high coefficient. Prints per case the
slip (mm), whether the box dropped, peak and mean gripper motor torque and wrist torque, then
whether the claim holds: the law with the true and the estimated mu holds every box with lower
peak and mean gripper torque than position grasping. ``--plots`` writes the torque and slip
figures (docs/figures/friction_grasp_*.png).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

CONTROLLERS = ("position", "true mu", "estimated mu", "constant mu", "3x true mu")


def _run(materials: list[str]) -> list[dict[str, Any]]:
    from yori.grasping.camera import estimate_friction, render_object
    from yori.grasping.rotation import simulate_rotation
    from yori.learning.materials import material
    from yori.learning.shipped import load_shipped

    constant = load_shipped().baseline
    rows = []
    for name in materials:
        mu = material(name).friction
        est = estimate_friction(render_object(name))
        law = {
            "position": None,
            "true mu": mu,
            "estimated mu": est,
            "constant mu": constant,
            "3x true mu": 3.0 * mu,
        }
        for mass in (0.1, 0.2):
            for ctrl in CONTROLLERS:
                out = simulate_rotation(mass, mu, law[ctrl])
                rows.append(
                    {
                        "material": name,
                        "mu": mu,
                        "mass": mass,
                        "ctrl": ctrl,
                        "law_mu": law[ctrl],
                        "out": out,
                    }
                )
    return rows


def _print(rows: list[dict[str, Any]]) -> None:
    print(
        "| material (mu) | box | grasp | law's mu | slip mm | dropped | peak / mean gripper "
        "N m | peak / mean wrist N m |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        o = r["out"]
        law = "-" if r["law_mu"] is None else f"{r['law_mu']:.3f}"
        slip = ">25" if o.dropped else f"{o.slip_mm:.2f}"
        print(
            f"| {r['material']} ({r['mu']:.3f}) | {r['mass'] * 1000:.0f} g | {r['ctrl']} | {law} "
            f"| {slip} | {'yes' if o.dropped else 'no'} | {o.peak_grip_torque:.3f} / "
            f"{o.mean_grip_torque:.3f} | {o.peak_wrist_torque:.2f} / {o.mean_wrist_torque:.2f} |"
        )
    print()
    for ctrl in CONTROLLERS:
        sel = [r for r in rows if r["ctrl"] == ctrl]
        held = sum(not r["out"].dropped and r["out"].slip_mm < 2.0 for r in sel)
        pk = np.mean([r["out"].peak_grip_torque for r in sel])
        mn = np.mean([r["out"].mean_grip_torque for r in sel])
        print(
            f"{ctrl:13s}: held {held}/{len(sel)} boxes (slip < 2 mm), gripper torque peak "
            f"{pk:.3f} N m, mean {mn:.3f} N m (averaged over the boxes)"
        )
    by_case: dict[tuple[str, float], dict[str, Any]] = {}
    for r in rows:
        by_case.setdefault((r["material"], r["mass"]), {})[r["ctrl"]] = r["out"]
    claim = all(
        not c[k].dropped
        and c[k].slip_mm < 2.0
        and c[k].peak_grip_torque < c["position"].peak_grip_torque
        and c[k].mean_grip_torque < c["position"].mean_grip_torque
        for c in by_case.values()
        for k in ("true mu", "estimated mu")
    )
    print(
        f"\nclaim (law with true and estimated mu holds every box with lower peak and mean "
        f"gripper torque than position grasping): {'holds' if claim else 'FAILS'}"
    )


def _plots(rows: list[dict[str, Any]], folder: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    name = "wood" if any(r["material"] == "wood" for r in rows) else rows[0]["material"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
    for ax, mass in zip(axes, (0.1, 0.2), strict=True):
        for r in rows:
            if r["material"] == name and r["mass"] == mass and r["ctrl"] != "3x true mu":
                o = r["out"]
                ax.plot(o.time, o.grip_torque, label=r["ctrl"])
        ax.set_title(f"{mass * 1000:.0f} g {name} box, rapid half turn and back")
        ax.set_xlabel("time [s]")
    axes[0].set_ylabel("gripper motor torque [N m]")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(folder / "friction_grasp_torque.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    styles = {"estimated mu": "-", "constant mu": ":", "3x true mu": "--"}
    shown = [m for m in ("sand", "wood", "rubber") if any(r["material"] == m for r in rows)]
    for k, mat in enumerate(shown or [rows[0]["material"]]):
        for r in rows:
            if r["material"] == mat and r["mass"] == 0.2 and r["ctrl"] in styles:
                o = r["out"]
                ax.plot(
                    o.time,
                    np.minimum(o.slip, 30.0),
                    styles[r["ctrl"]],
                    color=f"C{k}",
                    label=f"{mat}, {r['ctrl']}",
                )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("slip in the grip [mm] (clipped at 30)")
    ax.set_title("200 g boxes: estimated vs constant vs 3x too high mu")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(folder / "friction_grasp_slip.png", dpi=110)
    plt.close(fig)


def main() -> None:
    from yori.learning.materials import material_names

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--materials", nargs="+", default=list(material_names()))
    ap.add_argument("--plots", default=None, help="folder for the figures")
    args = ap.parse_args()
    rows = _run(args.materials)
    _print(rows)
    if args.plots:
        _plots(rows, Path(args.plots))


if __name__ == "__main__":
    main()
