"""Friction estimation on SMDRA (seed 4.3, Tables 4.2-4.3): four models on one held-out split.

Usage::

    YORI_SMDRA=DIR python benchmarks/friction_models.py [--data DIR] [--seed 0] [--epochs 30]
        [--size 64] [--width 16] [--save DIR]

Splits SMDRA's measured scenes 8:1:1 by scene (``--seed``) and trains, on the same training
scenes: the constant (the training pixels' mean mu), the small patch CNN
(:mod:`yori.learning.friction`, 600 steps), the U-Net and the TransUNet
(:mod:`yori.learning.dense`, ``--epochs`` each, ``--size`` pixels, first-level ``--width``).
Prints one table over the held-out scenes: each material's mean absolute error over its pixels,
their mean (the seed's "Mean MAE", beside its Table 4.3), parameters, training wall time and CPU
inference time per 256 x 256 RGB-D image; then the class head's mean IU and pixel accuracy
beside seed Table 4.2. The small CNN is given each sample's box (it answers one surface at a
time); the dense models see the whole image. ``--save`` writes the two dense models there.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

SEED_MAE = {"U-Net": 0.24, "TransUNet": 0.13}
SEED_IU = {"U-Net": 0.913}  # Table 4.2, U-Net (RGB-D)


def _cnn_maps(model: Any, scenes: Any) -> np.ndarray:
    """The patch CNN's estimate of every measured region, painted over the region's pixels."""
    from yori.learning.smdra import PATCH_SIZE, cut_patch, read_scene

    maps = np.zeros(scenes.friction.shape, np.float64)
    for r in scenes.regions:
        if r.friction is None:
            continue
        name = scenes.names[r.scene]
        full = read_scene(
            scenes.root / f"image_IR_{name}.png", scenes.root / f"image_DEPTH_{name}.png"
        )
        from yori.learning.smdra import _inside

        patch = cut_patch(full, _inside(list(r.box), full), PATCH_SIZE)
        maps[r.scene][r.mask] = float(model.estimate(patch))
    return maps


def _ms_per_image(fn: Any, repeat: int = 20) -> float:
    rng = np.random.default_rng(0)
    image = rng.random((256, 256, 4)).astype(np.float32)
    fn(image)
    start = time.perf_counter()
    for _ in range(repeat):
        fn(image)
    return 1000.0 * (time.perf_counter() - start) / repeat


def main() -> None:
    import torch

    from yori.learning.dense import DenseConfig, score_maps, train_dense
    from yori.learning.friction import TrainConfig, train_friction
    from yori.learning.smdra import PATCH_SIZE, cut_patch, load_patches
    from yori.learning.smdra_scenes import load_scenes, resize_scene

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=None, help="SMDRA folder (default: $YORI_SMDRA)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--epochs", type=int, default=30)
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--width", type=int, default=16)
    ap.add_argument("--save", default=None, help="folder to save the dense models in")
    args = ap.parse_args()
    torch.set_num_threads(1)
    scenes = load_scenes(args.data, size=args.size)
    train, _val, test = scenes.split(args.seed)
    ptrain, _pval, _ptest = load_patches(args.data).split(seed=args.seed)
    rows: list[tuple[str, Any, int, float, float]] = []
    base = float(train.friction[train.measured].mean())
    rows.append(
        ("constant mean", score_maps(np.full(test.friction.shape, base), None, test), 0, 0.0, 0.0)
    )
    start = time.perf_counter()
    cnn, _ = train_friction(ptrain, TrainConfig(seed=args.seed, threads=1))
    wall = time.perf_counter() - start
    ms = _ms_per_image(lambda im: cnn.estimate(cut_patch(im, (0, 0, 256, 256), PATCH_SIZE)))
    n_par = sum(p.numel() for p in cnn.net.parameters())
    rows.append(
        ("small CNN (patch)", score_maps(_cnn_maps(cnn, test), None, test), n_par, wall, ms)
    )
    for label, arch in (("U-Net", "unet"), ("TransUNet", "transunet")):
        cfg = DenseConfig(arch=arch, width=args.width, epochs=args.epochs, seed=args.seed)
        start = time.perf_counter()
        model, _ = train_dense(train, cfg)
        wall = time.perf_counter() - start

        def infer(im: np.ndarray, model: Any = model) -> Any:
            mu, _ = model.predict(resize_scene(im, model.size)[None])
            return np.kron(mu[0], np.ones((256 // model.size, 256 // model.size)))

        n_par = sum(p.numel() for p in model.net.parameters())
        rows.append((label, model.evaluate(test), n_par, wall, _ms_per_image(infer)))
        if args.save:
            Path(args.save).mkdir(parents=True, exist_ok=True)
            model.save(Path(args.save) / f"{arch}.pt")
    _print(rows, args, len(train), len(test))


def _print(rows: list[tuple[str, Any, int, float, float]], args: Any, n_tr: int, n_te: int) -> None:
    materials = sorted(rows[0][1].per_material)
    print(
        f"held-out: {n_te} scenes (train {n_tr}), split seed {args.seed}; dense models "
        f"{args.size} x {args.size}, width {args.width}, {args.epochs} epochs\n"
    )
    print(
        "| model | " + " | ".join(materials) + " | mean MAE | seed (Table 4.3) | params "
        "| train s | ms / 256x256 |"
    )
    print("|---" * (len(materials) + 6) + "|")
    for label, score, n_par, wall, ms in rows:
        cells = " | ".join(f"{score.per_material[m][0]:.3f}" for m in materials)
        seed = f"{SEED_MAE[label]:.2f}" if label in SEED_MAE else "-"
        print(
            f"| {label} | {cells} | {score.mae:.3f} | {seed} | {n_par:,} | {wall:.0f} | {ms:.1f} |"
        )
    print("\n| model | mean IU | pixel accuracy | seed mean IU (Table 4.2, RGB-D) |")
    print("|---|---|---|---|")
    for label, score, *_ in rows[2:]:
        seed = f"{SEED_IU[label]:.1%}" if label in SEED_IU else "-"
        print(f"| {label} | {score.mean_iu:.1%} | {score.pixel_accuracy:.1%} | {seed} |")


if __name__ == "__main__":
    main()
