"""Errors meant for people: each names where the problem is and what was expected."""

from __future__ import annotations

from typing import Any


class FlightdynError(Exception):
    """Base class of every error flightdyn raises on purpose (CLI exit code 2)."""


class InputError(FlightdynError):
    """A file or argument that cannot be accepted.

    Parameters name the *file* (or 'argument'), the dotted *field* path, the offending
    *value* and what was *expected*, so the message reads as one clear sentence.
    """

    def __init__(
        self,
        message: str | None = None,
        *,
        file: str | None = None,
        field: str | None = None,
        value: Any = None,
        expected: str | None = None,
    ):
        self.file, self.field, self.value, self.expected = file, field, value, expected
        if message is None:
            parts = []
            if file:
                parts.append(f"{file}")
            if field:
                parts.append(f"field '{field}'")
            where = ": ".join(parts) if parts else "input"
            message = f"{where}: got {value!r}"
            if expected:
                message += f"; expected {expected}"
        super().__init__(message)


class TrimError(FlightdynError):
    """A trim that cannot exist; names the violated constraint and the nearest value."""

    def __init__(self, message: str, *, constraint: str | None = None, nearest: Any = None):
        self.constraint, self.nearest = constraint, nearest
        super().__init__(message)


class GeometryError(InputError):
    """Bad lifting-surface or body geometry."""
