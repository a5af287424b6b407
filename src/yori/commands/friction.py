"""``yori-cli friction``: the learned friction estimate for grasping (seed chapter 4).

Usage::

    yori-cli friction estimate IMAGE DEPTH [--box X,Y,W,H] [--model FILE] [--mass KG]
    yori-cli friction train --out FILE [--arch cnn|unet|transunet] [--steps 600] [--epochs 30]
                            [--data DIR] [--seed 0]
    yori-cli friction eval FILE [--data DIR] [--seed 0]

``estimate`` reads one registered colour + depth image pair (any depth unit: depth is
standardised per image) and answers the friction coefficient of the surface inside ``--box``
(pixels: top-left corner, width, height; default the whole image): with the shipped estimator
(a U-Net, see ``src/yori/data/friction/MODEL_CARD.md``; no training, no dataset) the 10 %
quantile of its friction map over the box, and with ``--mass`` the grip force per finger the
friction-aware law asks for (level gripper, safety factor 3). ``--model`` takes a model saved by
``train`` instead (a ``cnn`` patch model needs ``--box``).

``train`` fits a model to the SMDRA scenes of the seed's 8:1:1 split (``--data``: the dataset
folder, default ``$YORI_SMDRA``; SMDRA is at https://github.com/donghunnoh/SMDRA, MIT licence),
prints the held-out per-material errors and saves it. ``eval`` scores a saved model on a split's
held-out scenes. Exit codes: 0 ok, 1 the shipped weights fail their hash check, 2 bad input (no
dataset, an unreadable image, a box outside it), 5 torch / pillow missing.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("friction", help="learned friction estimation for grasping (SMDRA)")
    fsub = p.add_subparsers(dest="friction_command", metavar="FRICTION_COMMAND")
    fsub.required = True

    est = fsub.add_parser("estimate", help="friction of a surface in an RGB-D image pair")
    est.add_argument("image", help="colour image (PNG, JPEG)")
    est.add_argument("depth", help="registered depth image, one channel, same size")
    est.add_argument("--box", help="X,Y,W,H of the surface, pixels (default: whole image)")
    est.add_argument("--model", help="a model saved by 'friction train' (default: shipped)")
    est.add_argument("--mass", type=float, help="object mass, kg: also print the grip force")
    est.set_defaults(func=_estimate)

    train = fsub.add_parser("train", help="fit a model, print its held-out score, save it")
    train.add_argument("--out", required=True, help="where to save the model (.pt)")
    train.add_argument(
        "--arch", choices=("cnn", "unet", "transunet"), default="cnn", help="default cnn"
    )
    train.add_argument("--steps", type=int, default=600, help="cnn training steps (600)")
    train.add_argument("--epochs", type=int, default=30, help="unet/transunet epochs (30)")
    _data_args(train)
    train.set_defaults(func=_train)

    ev = fsub.add_parser("eval", help="score a saved model on the held-out scenes")
    ev.add_argument("model", help="a model saved by 'friction train'")
    _data_args(ev)
    ev.set_defaults(func=_eval)


def _data_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--data", help="SMDRA folder (default: $YORI_SMDRA)")
    p.add_argument("--seed", type=int, default=0, help="split and training seed (default 0)")


def _print_patch_score(score: Any) -> None:
    print("| material | patches | model MAE | constant MAE |")
    print("|---|---|---|---|")
    for name, (mae, base, n) in score.per_material.items():
        print(f"| {name} | {n} | {mae:.3f} | {base:.3f} |")
    print(
        f"mean over materials: {score.mae:.3f} (constant {score.baseline_mae:.3f}); grips "
        f"that hold (safety factor 3): {score.holds:.0%} (constant {score.baseline_holds:.0%})"
    )


def _print_dense_score(score: Any, constant: Any) -> None:
    print("| material | pixels | model MAE | constant MAE |")
    print("|---|---|---|---|")
    for name, (mae, n) in score.per_material.items():
        print(f"| {name} | {n} | {mae:.3f} | {constant.per_material[name][0]:.3f} |")
    print(
        f"mean over materials: {score.mae:.3f} (constant {constant.mae:.3f}); "
        f"mean IU {score.mean_iu:.1%}, pixel accuracy {score.pixel_accuracy:.1%}"
    )


def _train(args: argparse.Namespace) -> int:
    if args.steps < 1 or args.epochs < 1:
        raise InvalidInputError(
            f"--steps and --epochs must be at least 1, got {args.steps} and {args.epochs}"
        )
    model = _train_cnn(args) if args.arch == "cnn" else _train_dense(args)
    model.save(args.out)
    print(f"model: {args.out}")
    return 0


def _train_cnn(args: argparse.Namespace) -> Any:
    from yori.learning.friction import TrainConfig, train_friction
    from yori.learning.smdra import load_patches

    train, _val, test = load_patches(args.data).split(seed=args.seed)
    model, losses = train_friction(train, TrainConfig(steps=args.steps, seed=args.seed))
    print(f"trained on {len(train)} patches, {args.steps} steps, final loss {losses[-1]:.4f}")
    _print_patch_score(model.evaluate(test))
    return model


def _train_dense(args: argparse.Namespace) -> Any:
    from yori.learning.dense import DenseConfig, train_dense
    from yori.learning.smdra_scenes import load_scenes

    scenes, _val, tests = load_scenes(args.data).split(args.seed)
    cfg = DenseConfig(arch=args.arch, epochs=args.epochs, seed=args.seed)
    model, losses = train_dense(scenes, cfg)
    print(f"trained on {len(scenes)} scenes, {args.epochs} epochs, loss {losses[-1]:.4f}")
    _print_dense(model, tests)
    return model


def _print_dense(model: Any, tests: Any) -> None:
    import numpy as np

    from yori.learning.dense import score_maps

    constant = score_maps(np.full(tests.friction.shape, model.baseline), None, tests)
    _print_dense_score(model.evaluate(tests), constant)


def _load(path: str) -> Any:
    """A saved model: the dense kind (``arch`` in the file) or the patch CNN."""
    from yori.learning.dense import DenseModel
    from yori.learning.friction import FrictionModel

    if not Path(path).is_file():
        raise InvalidInputError(f"no model at {path} (make one with 'yori-cli friction train')")
    try:
        return DenseModel.load(path)
    except KeyError:  # no "arch": a patch model
        pass
    except Exception as exc:  # torch.load's unpickling / zip / shape errors: not a model file
        raise InvalidInputError(_not_a_model(path, exc)) from None
    try:
        return FrictionModel.load(path)
    except Exception as exc:
        raise InvalidInputError(_not_a_model(path, exc)) from None


def _not_a_model(path: str, exc: Exception) -> str:
    first = (str(exc).strip().splitlines() or [""])[0][:120]
    return (
        f"{path} is not a friction model saved by 'yori-cli friction train' "
        f"({type(exc).__name__}: {first})"
    )


def _eval(args: argparse.Namespace) -> int:
    from yori.learning.dense import DenseModel

    model = _load(args.model)
    if isinstance(model, DenseModel):
        from yori.learning.smdra_scenes import load_scenes

        _train_part, _val, tests = load_scenes(args.data, size=model.size).split(args.seed)
        _print_dense(model, tests)
        return 0
    from yori.learning.smdra import load_patches

    _train_patches, _val_patches, test = load_patches(args.data).split(seed=args.seed)
    _print_patch_score(model.evaluate(test))
    return 0


def _parse_box(text: str | None, cols: int, rows: int) -> tuple[float, float, float, float]:
    if text is None:
        return 0.0, 0.0, float(cols), float(rows)
    try:
        box = tuple(float(v) for v in text.split(","))
    except ValueError:
        box = ()
    if len(box) != 4:
        raise InvalidInputError(f"--box: expected X,Y,W,H (4 numbers, pixels), got {text!r}")
    x, y, w, h = box
    if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > cols or y + h > rows:
        raise InvalidInputError(
            f"--box {text} is not inside the {cols} x {rows} image "
            "(x, y: its top-left corner; w, h > 0)"
        )
    return x, y, w, h


def _estimate(args: argparse.Namespace) -> int:
    from yori.grasping.force_law import level_grip_force
    from yori.learning.dense import DenseModel
    from yori.learning.smdra import PATCH_SIZE, cut_patch, read_scene

    if args.mass is not None and args.mass <= 0:
        raise InvalidInputError(f"--mass must be positive, got {args.mass}")
    if args.model is None:
        from yori.learning.shipped import load_shipped

        model: Any = load_shipped()
    else:
        model = _load(args.model)
    scene = read_scene(args.image, args.depth)
    rows, cols = scene.shape[:2]
    box = _parse_box(args.box, cols, rows)
    if isinstance(model, DenseModel):
        mu = _dense_region(model, scene, box)
    else:
        if args.box is None:
            raise InvalidInputError("a patch model (--arch cnn) needs --box X,Y,W,H")
        mu = float(model.estimate(cut_patch(scene, box, PATCH_SIZE)))
    print(f"friction coefficient: {mu:.3f}")
    if args.mass is not None:
        force = level_grip_force(args.mass, mu)
        print(f"grip force per finger (safety factor 3): {force:.2f} N")
    return 0


def _dense_region(model: Any, scene: Any, box: tuple[float, float, float, float]) -> float:
    """The dense model's 10 % quantile over the box (the box's pixels at the model's size)."""
    import numpy as np

    from yori.learning.smdra_scenes import resize_scene

    rows, cols = scene.shape[:2]
    s = model.size
    x, y, w, h = box
    mask = np.zeros((s, s), bool)
    c0, r0 = int(x * s / cols), int(y * s / rows)
    c1, r1 = (
        max(c0 + 1, int(np.ceil((x + w) * s / cols))),
        max(r0 + 1, int(np.ceil((y + h) * s / rows))),
    )
    mask[r0:r1, c0:c1] = True
    return float(model.region_friction(resize_scene(scene, s), mask))
