"""``yori-cli policy``: the learned box-receiving policies (seed chapter 5).

Usage::

    yori-cli policy train --kind lpt|diffusion --out policy.pt [--demos demos.npz]
                          [--trials 10] [--steps N] [--seed 0]
    yori-cli policy eval POLICY|lpt|diffusion [--trials 1] [--seed 1]

``train`` fits a Diffusion Policy or a Latent Plan Transformer on a demonstration file (made by
``yori-cli demo generate``; default: the seed-0 set with ``--trials`` per condition, generated
on the fly) and saves it.
``eval`` scores a saved policy, or the shipped one named ``lpt`` / ``diffusion``, on held-out
demonstrations (another seed of the human model): closed-loop catches on their throws, the
closest approach and the time per action. Exit codes: 0 ok, 2 bad input, 5 torch missing.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("policy", help="learned box-receiving policies (train, eval)")
    psub = p.add_subparsers(dest="policy_command", metavar="POLICY_COMMAND")
    psub.required = True
    tr = psub.add_parser("train", help="train a diffusion policy or an LPT on demonstrations")
    tr.add_argument("--kind", required=True, choices=("diffusion", "lpt"))
    tr.add_argument("--out", required=True, help="where to save the policy (.pt)")
    tr.add_argument("--demos", help="demonstration file (default: generate the seed-0 set)")
    tr.add_argument("--steps", type=int, help="training steps (default: diffusion 1500, lpt 500)")
    tr.add_argument(
        "--trials",
        type=int,
        help="trials per condition of the generated set "
        "(default: what made the shipped weights, diffusion 5, lpt 10)",
    )
    tr.add_argument(
        "--obs-noise",
        type=float,
        help="observation noise in training (default: diffusion 0, lpt 0.1, normalised units)",
    )
    tr.add_argument("--seed", type=int, default=0)
    tr.set_defaults(func=_train)
    ev = psub.add_parser("eval", help="score a policy on held-out demonstrations")
    ev.add_argument("policy", help="a policy file, or 'lpt' / 'diffusion' for the shipped one")
    ev.add_argument("--trials", type=int, default=1, help="held-out trials per condition")
    ev.add_argument("--seed", type=int, default=1, help="seed of the held-out set (default 1)")
    ev.set_defaults(func=_eval)


def _plane() -> Any:
    import numpy as np

    from yori.learning.receive.retarget import ArmPlane
    from yori.robot.model import RobotModel

    robot = RobotModel.load()
    return ArmPlane.of(robot, "right", np.zeros(robot.nq))


def _train(args: argparse.Namespace) -> int:
    import numpy as np

    from yori._optional import require
    from yori.learning.receive.dataset import generate, load
    from yori.learning.receive.episodes import to_episodes
    from yori.learning.receive.train import SHIPPED, TrainConfig, train_diffusion, train_lpt
    from yori.learning.receive.weights_io import save_policy

    torch = require("torch")
    torch.set_num_threads(1)  # small networks: one thread is the fastest, and shares the CPU
    dflt = SHIPPED[args.kind]
    steps = int(args.steps if args.steps is not None else dflt["steps"])
    trials = int(args.trials if args.trials is not None else dflt["trials"])
    noise = float(args.obs_noise if args.obs_noise is not None else dflt["obs_noise"])
    if steps < 1 or trials < 1 or noise < 0.0:
        raise InvalidInputError(
            f"--steps and --trials must be at least 1 and --obs-noise >= 0 (got {steps}, "
            f"{trials}, {noise})"
        )
    demos = load(args.demos) if args.demos else generate(trials, 0)
    ep = to_episodes(demos, _plane())
    cfg = TrainConfig(steps=steps, seed=args.seed, obs_noise=noise)
    if args.kind == "diffusion":
        model, losses = train_diffusion(ep, cfg)
        save_policy(args.out, "diffusion", model, ep.norm, ep.q0)
    else:
        model, losses = train_lpt(ep, cfg)
        save_policy(args.out, "lpt", model, ep.norm, ep.q0, float(np.max(ep.ret)))
    print(
        f"{args.kind}: {len(demos)} demonstrations, {steps} steps, loss {losses[0]:.3f} -> "
        f"{float(np.mean(losses[-20:])):.3f}; saved {args.out}"
    )
    return 0


def _eval(args: argparse.Namespace) -> int:
    import numpy as np

    from yori.learning.receive.dataset import generate
    from yori.learning.receive.evaluate import evaluate
    from yori.learning.receive.weights_io import KINDS, load_policy, shipped

    if args.trials < 1:
        raise InvalidInputError(f"--trials must be at least 1, got {args.trials}")
    pol = (
        shipped(args.policy)
        if args.policy in KINDS and not Path(args.policy).exists()
        else load_policy(args.policy)
    )
    demos = generate(args.trials, args.seed)
    score = evaluate(pol, demos, _plane())
    print(
        f"{pol.kind}: caught {score.catches}/{score.trials} held-out throws; closest approach "
        f"median {float(np.median(score.closest)):.3f} m, max {float(score.closest.max()):.3f} m; "
        f"{score.act_seconds * 1e3:.2f} ms per action"
    )
    return 0
