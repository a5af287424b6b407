"""Text from a file or a log, made safe to print on a terminal.

A recipe's step name, a log's reason or a fault message may hold control characters (written
as YAML escapes such as ``"\\e[31m"``) that a terminal would obey -- colour, cursor moves, a
title change -- or invisible characters (zero width, right-to-left override) that make a name
read as another. :func:`shown` writes every such character as a visible escape (``\\x1b``,
``\\u202e``); ordinary text, accents and other scripts pass unchanged.
"""

from __future__ import annotations

import re
import unicodedata

__all__ = ["invisible", "shown"]

_SUSPECT = re.compile(
    "[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200b-\u200f\u202a-\u202e\u2060-\u2069\ufeff\ufff9-\ufffb]"
)


def invisible(text: str) -> re.Match[str] | None:
    """The first control, format (zero-width, bidi) or otherwise invisible character, if any."""
    match = _SUSPECT.search(text)
    if match is not None:
        return match
    for m in re.finditer(r"[^\x00-\x7f]", text):
        if unicodedata.category(m.group())[0] == "C":  # Cc, Cf, Cs, Co, Cn
            return m
    return None


def _escape(ch: str) -> str:
    code = ord(ch)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def shown(text: object) -> str:
    """``text`` with control and invisible characters escaped (tab and newline kept)."""
    s = str(text)
    if invisible(s) is None:
        return s
    out = []
    for ch in s:
        if ch in "\t\n":
            out.append(ch)
        elif _SUSPECT.match(ch) or (ord(ch) > 0x7F and unicodedata.category(ch)[0] == "C"):
            out.append(_escape(ch))
        else:
            out.append(ch)
    return "".join(out)
