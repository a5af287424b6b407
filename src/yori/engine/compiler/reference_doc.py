"""Generated parts of docs/recipes.md: the skill parameter tables and the diagnostic codes.

``python -m yori.engine.compiler.reference_doc docs/recipes.md`` rewrites the text between the
``<!-- generated:skills -->`` / ``<!-- generated:codes -->`` markers and their ``<!-- end -->``;
a test fails when the committed file is out of date.
"""

from __future__ import annotations

import re
import sys
import typing
from pathlib import Path
from typing import Any

from yori.schemas.diagnostics import CODES
from yori.skills.registry import REGISTRY, SkillRegistry

__all__ = ["codes_markdown", "refresh", "skills_markdown"]


def _describe(ann: Any) -> list[str]:
    """Readable alternatives of a type annotation (quantities, names, choices, plain types)."""
    if ann is type(None):
        return []
    for meta in getattr(ann, "__metadata__", ()):
        if type(meta).__name__ == "QuantityOf":
            return [meta.dimension.value]
        if type(meta).__name__ == "Ref":
            return [f"{meta.kind} name"]
    origin = typing.get_origin(ann)
    if origin is typing.Literal:
        return [f"`{v}`" for v in typing.get_args(ann)]
    if origin in (list, tuple):
        inner = " or ".join(_describe(typing.get_args(ann)[0])) if typing.get_args(ann) else ""
        return [f"list of {inner}"]
    if origin is dict:
        return ["mapping"]
    args = typing.get_args(ann)
    if args and origin is not None and getattr(ann, "__metadata__", None) is None:
        return [alt for arg in args for alt in _describe(arg)]
    if args and getattr(ann, "__metadata__", None) is not None:
        return _describe(args[0])
    return [getattr(ann, "__name__", str(ann))]


def _type_text(info: Any) -> str:
    ann = info.annotation
    if info.metadata:
        ann = typing.Annotated[(ann, *info.metadata)]
    return " or ".join(dict.fromkeys(_describe(ann)))


def skills_markdown(registry: SkillRegistry = REGISTRY) -> str:
    out: list[str] = []
    for spec in registry:
        out.append(f"### `{spec.name}`\n\n{(spec.params.__doc__ or '').strip()}\n")
        out.append("| key | type | default | meaning |\n|---|---|---|---|")
        for name, info in spec.params.model_fields.items():
            if info.is_required():
                default = "**required**"
            elif info.default_factory is not None:
                default = "`[]`" if info.default_factory is list else "(see meaning)"
            else:
                default = f"`{info.default}`"
            kind = _type_text(info).replace("|", "\\|")
            out.append(f"| `{name}` | {kind} | {default} | {info.description or ''} |")
        out.append("")
    return "\n".join(out)


def codes_markdown() -> str:
    rows = ["| code | meaning |", "|---|---|"]
    rows += [f"| `{code}` | {text} |" for code, text in CODES.items()]
    return "\n".join(rows) + "\n"


def _replacer(body: str) -> typing.Callable[[re.Match[str]], str]:
    def _sub(match: re.Match[str]) -> str:
        return match.group(1) + body + match.group(2)

    return _sub


def refresh(text: str) -> str:
    """``text`` with both generated blocks regenerated."""
    for name, body in (("skills", skills_markdown()), ("codes", codes_markdown())):
        pattern = re.compile(rf"(<!-- generated:{name} -->\n).*?(<!-- end -->)", re.S)
        text = pattern.sub(_replacer(body), text)
    return text


if __name__ == "__main__":  # pragma: no cover
    target = Path(sys.argv[1])
    target.write_text(refresh(target.read_text(encoding="utf-8")), encoding="utf-8")
