"""The one IK interface: targets, results, the solver base class with restarts, the registry.

Every backend answers ``solve(targets, seed_q, limits) -> IKResult`` for targets on one arm or on
both arms at once (the waist is shared), position-only or full SE(3). The base class runs the
seeded restarts, clamps to the limits and scores every attempt with the same independent
kinematics (the DH chain by default), so the residuals of all backends are comparable.
Backends register under a name with :func:`register_backend`; :func:`make_solver` looks the name
up (no if/elif factory).
"""

from __future__ import annotations

import enum
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple, TypeVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, NoSolutionFound, UnknownNameError
from yori.planning.ik.kinematics import DHKinematics, Kinematics
from yori.planning.ik.limits import JOINT_NAMES, JointLimits, chain_indices, check_arm
from yori.planning.ik.limits import default_limits as _default_limits
from yori.planning.ik.se3 import rotation_angle

__all__ = [
    "IKAttempt",
    "IKFailed",
    "IKOptions",
    "IKResult",
    "IKSolver",
    "IKStatus",
    "IKTarget",
    "TargetReport",
    "backend_names",
    "make_solver",
    "register_backend",
]

FloatArray = NDArray[np.float64]
_FRAMES = ("ee", "tcp")


class IKFailed(NoSolutionFound):
    """Raised by :meth:`IKResult.raise_if_failed`; the message names the residual."""


@dataclass(frozen=True)
class IKTarget:
    """A goal for one arm frame ('ee' = wrist centre, 'tcp' = tool point), body frame.

    Give ``pose`` (4x4) for a full SE(3) target or ``position`` (3) for position only.
    Weights scale the position (per m) and orientation (per rad) errors in least squares.
    """

    arm: str
    pose: FloatArray | None = None
    position: FloatArray | None = None
    frame: str = "tcp"
    position_weight: float = 1.0
    orientation_weight: float = 1.0

    def __post_init__(self) -> None:
        check_arm(self.arm)
        if self.frame not in _FRAMES:
            raise UnknownNameError("frame", self.frame, _FRAMES)
        if (self.pose is None) == (self.position is None):
            raise InvalidInputError("an IK target needs exactly one of pose (4x4) or position (3)")
        if self.pose is not None:
            T = np.array(self.pose, dtype=float)
            if T.shape != (4, 4) or not np.all(np.isfinite(T)):
                raise InvalidInputError(f"IK target pose must be a finite 4x4, got {T.shape}")
            R = T[:3, :3]
            if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
                raise InvalidInputError("IK target pose rotation is not a rotation matrix")
            T.setflags(write=False)
            object.__setattr__(self, "pose", T)
        else:
            p = np.array(self.position, dtype=float).reshape(-1)
            if p.shape != (3,) or not np.all(np.isfinite(p)):
                raise InvalidInputError(f"IK target position must be 3 finite numbers, got {p}")
            p.setflags(write=False)
            object.__setattr__(self, "position", p)
        if self.position_weight <= 0 or self.orientation_weight < 0:
            raise InvalidInputError("IK target weights must be positive")

    @classmethod
    def at_pose(cls, arm: str, pose: ArrayLike, frame: str = "tcp") -> IKTarget:
        return cls(arm=arm, pose=np.asarray(pose, dtype=float), frame=frame)

    @classmethod
    def at_position(cls, arm: str, position: ArrayLike, frame: str = "tcp") -> IKTarget:
        return cls(arm=arm, position=np.asarray(position, dtype=float), frame=frame)

    @property
    def frame_name(self) -> str:
        """The robot-model frame, e.g. 'left_tcp'."""
        return f"{self.arm}_{self.frame}"

    @property
    def position_only(self) -> bool:
        return self.pose is None

    @property
    def goal_position(self) -> FloatArray:
        if self.pose is not None:
            return self.pose[:3, 3]
        return cast(FloatArray, self.position)  # __post_init__: exactly one is set


@dataclass(frozen=True)
class IKOptions:
    """Options every backend shares."""

    restarts: int = 30  # random starts tried after the seed, until one succeeds
    seed: int = 0  # of the restart generator (results are deterministic)
    position_tolerance: float = 1e-5  # m, success threshold per target
    rotation_tolerance: float = 1e-4  # rad
    max_iterations: int = 200  # per start, for iterative backends
    restart_margin: float = 0.05  # rad kept from the limits when sampling starts


class IKStatus(enum.Enum):
    SUCCESS = "success"
    NOT_CONVERGED = "not_converged"  # no start met the tolerance
    UNREACHABLE = "unreachable"  # the backend proved the target out of reach


@dataclass(frozen=True)
class TargetReport:
    """How close one target came: errors, and whether it is within tolerance."""

    frame: str
    position_error: float  # m
    rotation_error: float | None  # rad; None for a position-only target
    reached: bool


@dataclass(frozen=True)
class IKResult:
    """The outcome of a solve (a value: check ``success``, or call ``raise_if_failed``)."""

    status: IKStatus
    q: FloatArray  # 11 joints, model convention (best attempt when failed)
    position_residual: float  # worst over targets, m
    rotation_residual: float  # worst over targets, rad (0 for position-only)
    iterations: int  # summed over starts
    starts: int
    targets: tuple[TargetReport, ...]
    backend: str
    reason: str = ""
    limits_hit: tuple[str, ...] = ()

    @property
    def success(self) -> bool:
        return self.status is IKStatus.SUCCESS

    def raise_if_failed(self) -> IKResult:
        if not self.success:
            raise IKFailed(self.reason)
        return self


class IKAttempt(NamedTuple):
    """What a backend returns for one start."""

    q: FloatArray  # 11 joints
    iterations: int
    note: str = ""  # backend-specific detail for a failure report
    final: bool = False  # restarts cannot change the answer (e.g. analytic, full pose)
    unreachable: bool = False  # proven out of reach


@dataclass
class IKSolver(ABC):
    """Base of every IK backend. Subclasses implement :meth:`solve_from` for one start."""

    options: IKOptions = field(default_factory=IKOptions)
    kinematics: Kinematics = field(default_factory=DHKinematics)  # scores every attempt
    name: ClassVar[str] = ""

    @abstractmethod
    def solve_from(
        self, targets: Sequence[IKTarget], q0: FloatArray, limits: JointLimits
    ) -> IKAttempt:
        """One solve from the start ``q0`` (11 joints, within ``limits``)."""

    def solve(
        self,
        targets: IKTarget | Sequence[IKTarget],
        seed_q: ArrayLike | None = None,
        limits: JointLimits | None = None,
    ) -> IKResult:
        """Reach ``targets`` from ``seed_q`` (default home), with seeded random restarts."""
        tgts = (targets,) if isinstance(targets, IKTarget) else tuple(targets)
        if not tgts:
            raise InvalidInputError("IK needs at least one target")
        frames = [t.frame_name for t in tgts]
        if len(set(frames)) != len(frames):
            raise InvalidInputError(f"IK targets name a frame twice: {frames}")
        lim = limits or _default_limits()
        q_seed = np.zeros(len(JOINT_NAMES)) if seed_q is None else np.asarray(seed_q, float)
        if q_seed.shape != (len(JOINT_NAMES),):
            raise InvalidInputError(f"seed_q needs {len(JOINT_NAMES)} joints, got {q_seed.shape}")
        moving = sorted({i for t in tgts for i in chain_indices(t.arm)})
        rng = np.random.default_rng(self.options.seed)
        best: tuple[float, FloatArray, tuple[TargetReport, ...], IKAttempt] | None = None
        iterations = starts = 0
        for k in range(self.options.restarts + 1):
            q0 = lim.clip(q_seed)
            if k:
                q0[moving] = lim.sample(rng, self.options.restart_margin)[moving]
            attempt = self.solve_from(tgts, q0, lim)
            starts += 1
            iterations += attempt.iterations
            q = lim.clip(attempt.q)
            reports = self.evaluate(tgts, q)
            score = _score(reports, self.options)
            if best is None or score < best[0]:
                best = (score, q, reports, attempt)
            if all(r.reached for r in reports) or attempt.final or attempt.unreachable:
                break
        _, q, reports, attempt = cast(
            tuple[float, FloatArray, tuple[TargetReport, ...], IKAttempt], best
        )
        return self._result(q, reports, attempt, iterations, starts, lim)

    def evaluate(self, targets: Sequence[IKTarget], q: FloatArray) -> tuple[TargetReport, ...]:
        """Errors of ``q`` against each target, by ``self.kinematics``."""
        out = []
        for t in targets:
            T = self.kinematics.fk(q, t.frame_name)
            pe = float(np.linalg.norm(T[:3, 3] - t.goal_position))
            re = None if t.pose is None else rotation_angle(T[:3, :3].T @ t.pose[:3, :3])
            ok = pe <= self.options.position_tolerance and (
                re is None or re <= self.options.rotation_tolerance
            )
            out.append(
                TargetReport(frame=t.frame_name, position_error=pe, rotation_error=re, reached=ok)
            )
        return tuple(out)

    def _result(
        self,
        q: FloatArray,
        reports: tuple[TargetReport, ...],
        attempt: IKAttempt,
        iterations: int,
        starts: int,
        lim: JointLimits,
    ) -> IKResult:
        pos = max(r.position_error for r in reports)
        rot = max((r.rotation_error or 0.0) for r in reports)
        ok = all(r.reached for r in reports)
        hit = lim.at_limit(q)
        status = (
            IKStatus.SUCCESS
            if ok
            else IKStatus.UNREACHABLE
            if attempt.unreachable
            else IKStatus.NOT_CONVERGED
        )
        reason = ""
        if not ok:
            worst = ", ".join(
                f"{r.frame}: position residual {r.position_error:.3g} m"
                + ("" if r.rotation_error is None else f", rotation {r.rotation_error:.3g} rad")
                for r in reports
                if not r.reached
            )
            reason = (
                f"{self.name} IK failed after {starts} start(s): {worst} "
                f"(tolerance {self.options.position_tolerance:g} m / "
                f"{self.options.rotation_tolerance:g} rad)"
            )
            if hit:
                reason += f"; joints at a limit: {', '.join(hit)}"
            if attempt.note:
                reason += f"; {attempt.note}"
        return IKResult(
            status=status,
            q=q,
            position_residual=pos,
            rotation_residual=rot,
            iterations=iterations,
            starts=starts,
            targets=reports,
            backend=self.name,
            reason=reason,
            limits_hit=hit,
        )


def _score(reports: tuple[TargetReport, ...], opt: IKOptions) -> float:
    return sum(
        r.position_error / opt.position_tolerance
        + (r.rotation_error or 0.0) / opt.rotation_tolerance
        for r in reports
    )


_REGISTRY: dict[str, type[IKSolver]] = {}
_S = TypeVar("_S", bound=type[IKSolver])


def register_backend(name: str) -> Callable[[_S], _S]:
    """Class decorator: make a backend available to :func:`make_solver` as ``name``."""

    def deco(cls: _S) -> _S:
        cls.name = name
        _REGISTRY[name] = cls
        return cls

    return deco


def backend_names() -> tuple[str, ...]:
    _load_builtin_backends()
    return tuple(sorted(_REGISTRY))


def make_solver(name: str, **kwargs: object) -> IKSolver:
    """An IK backend by registry name ('analytic', 'wdls', 'mink', 'placo')."""
    _load_builtin_backends()
    cls = _REGISTRY.get(name)
    if cls is None:
        raise UnknownNameError("IK backend", name, _REGISTRY)
    return cls(**kwargs)  # type: ignore[arg-type]


def _load_builtin_backends() -> None:
    # Importing the modules registers them; they import their heavy packages lazily.
    import yori.planning.ik.backends  # noqa: F401
