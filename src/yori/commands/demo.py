"""``yori-cli demo``: demonstrations for box receiving (seed chapter 5).

Usage::

    yori-cli demo generate --out demos.npz [--trials 5] [--seed 0]
    yori-cli demo show demos.npz
    yori-cli demo extract VIDEO|FRAMES_DIR --out keypoints.npz [--fps F] [--pixel-size M]

``generate`` makes the seed's set (5 box types x 2 weights x 2 motion types x ``--trials``)
with the human receiving model and runs it through the keypoint pipeline (confidence gating,
zero-lag low-pass, simplified skeleton, retargeting, inverse dynamics); ``show`` summarises a
file per motion type (peak torque, clipped frames); ``extract`` runs BlazePose (mediapipe
0.10.14, its models inside the wheel: offline) on every frame and writes the right arm's
keypoints (``times``, ``xy`` pixels, ``confidence``, ``names``, ``pixel_size``) and prints how
often each was seen. Format: ``docs/receive.md``. Exit codes: 0 ok, 2 bad input (unreadable
file, bad option), 5 mediapipe / opencv missing.
"""

from __future__ import annotations

import argparse
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("demo", help="box-receiving demonstrations (generate, show, extract)")
    dsub = p.add_subparsers(dest="demo_command", metavar="DEMO_COMMAND")
    dsub.required = True
    gen = dsub.add_parser("generate", help="make the demonstration set with the human model")
    gen.add_argument("--out", required=True, help="where to write the set (.npz)")
    gen.add_argument("--trials", type=int, default=5, help="trials per condition (default 5)")
    gen.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    gen.set_defaults(func=_generate)
    show = dsub.add_parser("show", help="summarise a demonstration file")
    show.add_argument("file", help="a file written by 'demo generate'")
    show.set_defaults(func=_show)
    ex = dsub.add_parser("extract", help="BlazePose keypoints of a video or a frame directory")
    ex.add_argument("source", help="a video file, or a directory of images (sorted by name)")
    ex.add_argument("--out", required=True, help="where to write the keypoints (.npz)")
    ex.add_argument("--fps", type=float, help="frame rate (default: the video's; frames 100)")
    ex.add_argument(
        "--pixel-size",
        type=float,
        default=0.006,
        help="metres per pixel in the plane of the throw (default 0.006)",
    )
    ex.set_defaults(func=_extract)


def _generate(args: argparse.Namespace) -> int:
    from yori.learning.receive.dataset import generate, save

    if args.trials < 1:
        raise InvalidInputError(f"--trials must be at least 1, got {args.trials}")
    demos = generate(args.trials, args.seed)
    save(args.out, demos)
    print(f"{len(demos)} demonstrations: {args.out}")
    return 0


def _show(args: argparse.Namespace) -> int:
    import numpy as np

    from yori.learning.receive.dataset import load

    demos = load(args.file)
    print("| motion | loaded | demos | peak torque N m (median) | frames clipped |")
    print("|---|---|---|---|---|")
    for mitigating in (False, True):
        for loaded in (False, True):
            part = [
                d
                for d in demos
                if d.meta["mitigating"] == mitigating and d.meta["loaded"] == loaded
            ]
            if not part:
                continue
            peak = float(np.median([d.peak_torque for d in part]))
            clipped = sum(d.clipped for d in part)
            name = "impact-mitigating" if mitigating else "direct"
            print(
                f"| {name} | {'yes' if loaded else 'no'} | {len(part)} | {peak:.1f} | {clipped} |"
            )
    return 0


def _extract(args: argparse.Namespace) -> int:
    import numpy as np

    from yori.learning.receive.detect import BLAZEPOSE, detect_frames, frames_of

    if not args.pixel_size > 0.0 or (args.fps is not None and not args.fps > 0.0):
        raise InvalidInputError("--pixel-size and --fps must be positive")
    frames, rate = frames_of(args.source, args.fps)
    xy, conf = detect_frames(frames)
    np.savez_compressed(
        args.out,
        times=np.arange(xy.shape[0]) / rate,
        xy=xy,
        confidence=conf,
        names=np.array(list(BLAZEPOSE)),
        pixel_size=np.array(args.pixel_size),
    )
    seen = ", ".join(
        f"{n} {float(np.mean(conf[:, k] >= 0.3)):.0%}" for k, n in enumerate(BLAZEPOSE)
    )
    print(f"{xy.shape[0]} frames at {rate:g} Hz; seen (confidence >= 0.3): {seen}; {args.out}")
    return 0
