"""``yori-cli friction``: the learned friction estimate for grasping (seed chapter 4).

Usage::

    yori-cli friction train --out friction.pt [--data DIR] [--steps 600] [--seed 0]
    yori-cli friction eval friction.pt [--data DIR] [--seed 0]
    yori-cli friction estimate friction.pt --rgb RGB.png --depth DEPTH.png --box X,Y,W,H
                                           [--mass KG]

``train`` fits the patch regressor (:mod:`yori.learning.friction`) to the SMDRA scenes of the
seed's 8:1:1 split (``--data``: the dataset folder, default ``$YORI_SMDRA`` or
``../shared/data/smdra``), prints the held-out per-material errors and saves the model.
``eval`` scores a saved model on a split's held-out scenes. ``estimate`` reads one registered
colour + depth image pair and answers the friction coefficient of the surface inside ``--box``
(pixels: top-left corner, width, height) and, with ``--mass``, the grip force per finger the
friction-aware law (safety factor 3) asks for. Exit codes: 0 ok, 2 bad input (no dataset, an
unreadable image, a box outside it), 5 torch / pillow missing.
"""

from __future__ import annotations

import argparse
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("friction", help="learned friction estimation for grasping (SMDRA)")
    fsub = p.add_subparsers(dest="friction_command", metavar="FRICTION_COMMAND")
    fsub.required = True

    train = fsub.add_parser("train", help="fit the patch regressor, print its score, save it")
    train.add_argument("--out", required=True, help="where to save the model (.pt)")
    train.add_argument("--steps", type=int, default=600, help="training steps (default 600)")
    _data_args(train)
    train.set_defaults(func=_train)

    ev = fsub.add_parser("eval", help="score a saved model on the held-out scenes")
    ev.add_argument("model", help="a model saved by 'friction train'")
    _data_args(ev)
    ev.set_defaults(func=_eval)

    est = fsub.add_parser("estimate", help="friction of one surface in an RGB-D image pair")
    est.add_argument("model", help="a model saved by 'friction train'")
    est.add_argument("--rgb", required=True, help="colour image (PNG, JPEG)")
    est.add_argument("--depth", required=True, help="registered depth image, one channel")
    est.add_argument("--box", required=True, help="X,Y,W,H of the surface, pixels")
    est.add_argument("--mass", type=float, help="object mass, kg: also print the grip force")
    est.set_defaults(func=_estimate)


def _data_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--data", help="SMDRA folder (default: $YORI_SMDRA or ../shared/data/smdra)")
    p.add_argument("--seed", type=int, default=0, help="split and training seed (default 0)")


def _print_score(score: Any) -> None:
    print("| material | patches | model MAE | constant MAE |")
    print("|---|---|---|---|")
    for name, (mae, base, n) in score.per_material.items():
        print(f"| {name} | {n} | {mae:.3f} | {base:.3f} |")
    print(
        f"mean over materials: {score.mae:.3f} (constant {score.baseline_mae:.3f}); grips "
        f"that hold (safety factor 3): {score.holds:.0%} (constant {score.baseline_holds:.0%})"
    )


def _train(args: argparse.Namespace) -> int:
    from yori.learning.friction import TrainConfig, train_friction
    from yori.learning.smdra import load_patches

    if args.steps < 1:
        raise InvalidInputError(f"--steps must be at least 1, got {args.steps}")
    train, _val, test = load_patches(args.data).split(seed=args.seed)
    model, losses = train_friction(train, TrainConfig(steps=args.steps, seed=args.seed))
    print(f"trained on {len(train)} patches, {args.steps} steps, final loss {losses[-1]:.4f}")
    _print_score(model.evaluate(test))
    model.save(args.out)
    print(f"model: {args.out}")
    return 0


def _load(path: str) -> Any:
    from pathlib import Path

    from yori.learning.friction import FrictionModel

    if not Path(path).is_file():
        raise InvalidInputError(f"no model at {path} (make one with 'yori-cli friction train')")
    try:
        return FrictionModel.load(path)
    except (RuntimeError, KeyError, OSError) as exc:
        raise InvalidInputError(f"{path} is not a friction model: {exc}") from None


def _eval(args: argparse.Namespace) -> int:
    from yori.learning.smdra import load_patches

    model = _load(args.model)
    _train_part, _val, test = load_patches(args.data).split(seed=args.seed)
    _print_score(model.evaluate(test))
    return 0


def _estimate(args: argparse.Namespace) -> int:
    from yori.learning.smdra import PATCH_SIZE, cut_patch, read_scene
    from yori.skills.builtin.grasp import friction_aware_force

    try:
        box = tuple(float(v) for v in args.box.split(","))
    except ValueError:
        box = ()
    if len(box) != 4:
        raise InvalidInputError(f"--box: expected X,Y,W,H (4 numbers, pixels), got {args.box!r}")
    model = _load(args.model)
    scene = read_scene(args.rgb, args.depth)
    mu = float(model.estimate(cut_patch(scene, box, PATCH_SIZE)))  # type: ignore[arg-type]
    print(f"friction coefficient: {mu:.3f}")
    if args.mass is not None:
        if args.mass <= 0:
            raise InvalidInputError(f"--mass must be positive, got {args.mass}")
        force = friction_aware_force(args.mass, mu)
        print(f"grip force per finger (safety factor 3): {force:.2f} N")
    return 0
