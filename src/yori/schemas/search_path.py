"""Where file references (``kitchen:``, ``use:``, ``robot:``) resolve: :class:`SearchPath`.

A reference is a relative POSIX path such as ``motions/fetch_basket.yaml``. It is looked up, in
order, in

1. the recipe root: the directory of the top-level file being validated or executed,
2. each directory of ``$YORI_PATH`` (``os.pathsep``-separated),
3. the package data directory ``yori/data/`` (so recipes work after a plain ``pip install``).

The first root holding the file wins. References are always root-relative (also inside a
motion file). A reference that is absolute, or that escapes its root (``../``, a symlink
pointing outside), is refused (``R006``); one found nowhere is ``R005``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path, PurePosixPath

__all__ = ["ReferenceError_", "SearchPath", "package_data_dir"]


class ReferenceError_(Exception):
    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


def package_data_dir() -> Path:
    """``yori/data/`` inside the installed package."""
    return Path(str(resources.files("yori"))) / "data"


@dataclass(frozen=True)
class SearchPath:
    """Ordered roots a reference may resolve in."""

    roots: tuple[Path, ...]

    @classmethod
    def for_file(cls, top_level: Path, env: str | None = None) -> SearchPath:
        """Recipe root of ``top_level``, then ``$YORI_PATH`` (or ``env``), then package data."""
        extra = os.environ.get("YORI_PATH", "") if env is None else env
        roots = [top_level.resolve().parent]
        roots += [Path(p).resolve() for p in extra.split(os.pathsep) if p]
        roots.append(package_data_dir().resolve())
        unique = tuple(dict.fromkeys(roots))
        return cls(unique)

    def resolve(self, ref: str) -> Path:
        """The file ``ref`` names; raises ``ReferenceError_`` with code R005 or R006."""
        pure = PurePosixPath(ref.replace("\\", "/"))
        if not ref or pure.is_absolute() or (pure.parts and pure.parts[0].endswith(":")):
            raise ReferenceError_(
                "R006", f"{ref!r} must be a relative path (resolved in {self._listing()})"
            )
        for root in self.roots:
            candidate = (root / pure).resolve()
            if not candidate.is_relative_to(root):
                raise ReferenceError_(
                    "R006", f"{ref!r} leaves its root {root}; references stay inside the roots"
                )
            if candidate.is_file():
                return candidate
            if candidate.exists():
                what = "a folder" if candidate.is_dir() else "a pipe, socket or device"
                raise ReferenceError_("R005", f"{ref!r} is {what} ({candidate}), not a file")
        raise ReferenceError_("R005", f"{ref!r} not found in {self._listing()}{self._hint(pure)}")

    def _hint(self, pure: PurePosixPath) -> str:
        """A did-you-mean and the files next to where ``pure`` was looked for."""
        from yori.exceptions import closest

        names: list[str] = []
        for root in self.roots:
            folder = root / pure.parent
            if folder.is_dir():
                names += [
                    str(pure.parent / f.name) if str(pure.parent) != "." else f.name
                    for f in sorted(folder.iterdir())
                    if f.suffix in (".yaml", ".yml") and f.is_file()
                ]
        names = list(dict.fromkeys(names))
        if not names:
            return ""
        best = closest(str(pure), names)
        mean = f" (did you mean {best!r}?)" if best else ""
        more = f", ... ({len(names) - 12} more)" if len(names) > 12 else ""
        return f"{mean}; files there: {', '.join(names[:12])}{more}"

    def display(self, path: Path) -> str:
        """``path`` relative to the working directory when possible (for messages)."""
        try:
            rel = os.path.relpath(path)
        except ValueError:
            return str(path)
        return str(path) if rel.startswith("..") else rel

    def _listing(self) -> str:
        return ", ".join(str(r) for r in self.roots)
