"""Errors of the kitchen package (all are :class:`yori.exceptions.InvalidInputError`)."""

from __future__ import annotations

from yori.exceptions import InvalidInputError

__all__ = ["KitchenLayoutError"]


class KitchenLayoutError(InvalidInputError):
    """A kitchen layout file is unreadable or invalid; names the file, key, line and column."""

    def __init__(
        self,
        source: str,
        message: str,
        key: str = "",
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.source = source
        self.key = key
        self.line = line
        self.column = column
        where = source if line is None else f"{source}:{line}:{column or 1}"
        what = f"{key}: {message}" if key else message
        super().__init__(f"{where}: {what}")
