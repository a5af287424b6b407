"""The validation ladder: ``static -> kinematic -> dynamic -> physics``, as a registry.

Each level is a function ``CheckContext -> Iterable[Diagnostic]`` registered under its name.
``static`` (compile + references + resources + tool state) is built in; the executor work
registers the higher levels::

    from yori.engine.validation.checks import register_level

    def kinematic(ctx: CheckContext) -> list[Diagnostic]: ...
    register_level("kinematic", kinematic)

:func:`validate_files` compiles each file, then runs every registered level up to the requested
one, in ladder order; a level runs only when every level below it passed. Levels in the ladder
that nobody registered yet are reported as *unavailable* (not silently passed).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yori.engine.compiler.compile import CompileResult, compile_file
from yori.engine.compiler.plan import Plan
from yori.engine.validation import progress
from yori.engine.validation.static_checks import static_checks
from yori.exceptions import EXIT_OK, EXIT_RUNTIME, InvalidInputError, UnknownNameError
from yori.schemas.diagnostics import Diagnostic, Severity
from yori.schemas.world import WorldIndex

__all__ = [
    "LADDER",
    "PROVIDERS",
    "CheckContext",
    "CheckFn",
    "FileReport",
    "Report",
    "levels_up_to",
    "register_level",
    "registered_levels",
    "validate_files",
]

LADDER: tuple[str, ...] = ("static", "kinematic", "dynamic", "physics")


@dataclass(frozen=True)
class CheckContext:
    """What a check level sees: the compiled plan of one file."""

    path: str
    plan: Plan
    compiled: CompileResult
    backend: str = "sim"
    """Where the physics level runs the dish: ``sim`` (MuJoCo) or ``bear`` (the emulated BEAR
    buses with MuJoCo behind the firmware models)."""


CheckFn = Callable[[CheckContext], Iterable[Diagnostic]]
_LEVELS: dict[str, CheckFn] = {}
PROVIDERS: dict[str, str] = {
    "kinematic": "yori.engine.validation.kinematic",
    "dynamic": "yori.engine.validation.kinematic",
    "physics": "yori.engine.validation.physics",
}
"""Level -> module that registers it on import (imported only when that level is asked for,
so ``--level static`` never imports pinocchio or MuJoCo)."""


def _load_providers(levels: Iterable[str]) -> None:
    import importlib
    import importlib.util

    for level in levels:
        module = PROVIDERS.get(level)
        if level in _LEVELS or module is None or importlib.util.find_spec(module) is None:
            continue
        importlib.import_module(module)


def register_level(name: str, check: CheckFn, *, replace: bool = False) -> None:
    """Register the check function of ladder level ``name``."""
    if name not in LADDER:
        raise UnknownNameError("validation level", name, LADDER)
    if name in _LEVELS and not replace:
        raise InvalidInputError(f"validation level {name!r} is already registered")
    _LEVELS[name] = check


def registered_levels() -> tuple[str, ...]:
    return tuple(level for level in LADDER if level in _LEVELS)


def levels_up_to(level: str) -> tuple[str, ...]:
    """Ladder levels up to and including ``level`` (``all`` = the whole ladder)."""
    if level == "all":
        return LADDER
    if level not in LADDER:
        raise UnknownNameError("validation level", level, (*LADDER, "all"))
    return LADDER[: LADDER.index(level) + 1]


def _static(ctx: CheckContext) -> list[Diagnostic]:
    return static_checks(ctx.plan)


register_level("static", _static)


def worst_exit(codes: Iterable[tuple[int, str]]) -> int:
    """The exit code of a set of errors ``(exit code, diagnostic code)``: an internal error
    (``X`` code, exit 1) outranks every other, else the highest code wins (0 when none)."""
    pairs = list(codes)
    if any(code.startswith("X") for _, code in pairs):
        return EXIT_RUNTIME
    return max((exit_code for exit_code, _ in pairs), default=EXIT_OK)


@dataclass(frozen=True)
class FileReport:
    """The outcome of validating one file."""

    path: str
    kind: str | None
    levels_run: tuple[str, ...]
    levels_unavailable: tuple[str, ...]
    diagnostics: tuple[Diagnostic, ...]
    seconds: float

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity is Severity.ERROR)

    @property
    def ok(self) -> bool:
        return not self.errors

    @property
    def internal(self) -> bool:
        """Whether an error is a bug of YORI's (``X`` codes), not of the file."""
        return any(d.code.startswith("X") for d in self.errors)

    @property
    def exit_code(self) -> int:
        """The worst error's code; an internal error (a bug, ``X`` codes) outranks the rest."""
        return worst_exit((d.exit_code, d.code) for d in self.errors)


@dataclass(frozen=True)
class Report:
    """Every file's report; ``exit_code`` is the worst of them (0 when all passed)."""

    level: str
    files: tuple[FileReport, ...]

    @property
    def exit_code(self) -> int:
        return worst_exit((f.exit_code, "X" if f.internal else "") for f in self.files)

    @property
    def ok(self) -> bool:
        return all(f.ok for f in self.files)

    def summary(self) -> str:
        errors = sum(len(f.errors) for f in self.files)
        warnings = sum(len(f.diagnostics) - len(f.errors) for f in self.files)
        bad = sum(1 for f in self.files if not f.ok)
        text = (
            f"{len(self.files)} file{'s' * (len(self.files) != 1)} checked: "
            f"{len(self.files) - bad} ok, {bad} invalid ({errors} error{'s' * (errors != 1)}, "
            f"{warnings} warning{'s' * (warnings != 1)})"
        )
        missing = sorted(
            {lvl for f in self.files for lvl in f.levels_unavailable}, key=LADDER.index
        )
        if missing:
            text += f"; level(s) not available yet: {', '.join(missing)}"
        return text


def validate_file(
    path: Path, level: str = "all", *, world: WorldIndex | None = None, backend: str = "sim"
) -> FileReport:
    """Compile ``path`` and run the ladder up to ``level``."""
    start = time.perf_counter()
    wanted = levels_up_to(level)
    _load_providers(wanted)
    compiled = compile_file(path, world=world)
    found = list(compiled.diagnostics)
    ran: list[str] = []
    unavailable: list[str] = []
    plan = compiled.plan
    for name in wanted:
        check = _LEVELS.get(name)
        if check is None:
            unavailable.append(name)
            continue
        if plan is None or any(d.severity is Severity.ERROR for d in found):
            break
        progress.report(progress.Stage(compiled.path, "level", name))
        found += list(check(CheckContext(compiled.path, plan, compiled, backend)))
        ran.append(name)
    done = FileReport(
        compiled.path,
        compiled.kind,
        tuple(ran),
        tuple(unavailable),
        tuple(found),
        time.perf_counter() - start,
    )
    progress.report(progress.Stage(done.path, "file", done=1.0, ok=done.ok))
    return done


def validate_files(
    paths: Sequence[Path],
    level: str = "all",
    *,
    world: WorldIndex | None = None,
    jobs: int = 1,
    backend: str = "sim",
) -> Report:
    """Validate every file in ``paths`` (none raises for bad input).

    ``jobs`` > 1: that many worker processes validate the files side by side (each file's
    checks are independent and deterministic: the same reports, in the order of ``paths``);
    a 2-core machine validates the shipped dishes in about half the time."""
    levels_up_to(level)
    workers = min(jobs, len(paths))
    if workers <= 1:
        return Report(
            level, tuple(validate_file(p, level, world=world, backend=backend) for p in paths)
        )
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    from functools import partial

    methods = multiprocessing.get_all_start_methods()
    # fork: the workers start with this process's imports (the parent has loaded little yet)
    context = multiprocessing.get_context("fork" if "fork" in methods else None)
    run = partial(validate_file, level=level, world=world, backend=backend)
    with (
        _forwarded(context) as forward,
        ProcessPoolExecutor(
            workers, mp_context=context,
            initializer=None if forward is None else partial(progress.forward_to, forward),
        ) as pool,
    ):  # fmt: skip
        # the biggest files first (planning time grows with a recipe's length): the workers
        # then end about together
        futures = {p: pool.submit(run, p) for p in sorted(set(paths), key=_size, reverse=True)}
        return Report(level, tuple(futures[p].result() for p in paths))


@contextmanager
def _forwarded(context: Any) -> Iterator[Any]:
    """The queue the workers report their progress to, shown here by a thread (None when
    nobody listens)."""
    if not progress.listening():
        yield None
        return
    import threading

    queue = context.Queue()

    def drain() -> None:
        while (stage := queue.get()) is not None:
            progress.report(stage)

    thread = threading.Thread(target=drain, daemon=True)
    thread.start()
    try:
        yield queue
    finally:
        queue.put(None)
        thread.join()


def _size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError:
        return 0  # validate_file reports it
