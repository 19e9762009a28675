"""Pydantic's validation errors as flightdyn's messages: one line per problem naming the
file, the dotted field path, the value and what was expected (``InputError``, exit code 2
in the command line), with the nearest known key suggested for a misspelt one.

Validators raise :class:`Problem` (a ``ValueError``) to give their expectation in words,
and, where the problem lies below or beside the validated value, its sub-path and value.
"""

from __future__ import annotations

import difflib
import types
from typing import Annotated, Any, Callable, Mapping, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError
from pydantic_core import InitErrorDetails

from ...errors import InputError

#: at most this many problems are listed, then "... and N more problem(s)"
MAX_LINES = 5

_RAW = object()  # Problem.value: "the value pydantic validated" (the default)


class Problem(ValueError):
    """A validator's finding, in the words of the message.

    Parameters
    ----------
    expected : str
        What the field should hold ("a positive value", "min < max").
    at : tuple, optional
        Sub-path of the field the problem belongs to, relative to the validated value
        (``("max_thrust",)`` from a model validator of a propulsion entry).
    value : object, optional
        The value to show; by default the input of the validated value.

    Examples
    --------
    >>> from flightdyn.io.schema import LimitsSpec, validate
    >>> validate(LimitsSpec, {"nz_min": 5, "nz_max": 3.8}, file="plane.yaml", field="limits")
    Traceback (most recent call last):
    ...
    flightdyn.errors.InputError: plane.yaml: field 'limits': got {'nz_min': 5.0, 'nz_max': 3.8}; expected nz_min < nz_max
    """

    def __init__(self, expected: str, *, at: tuple = (), value: Any = _RAW):
        super().__init__(expected)
        self.expected, self.at, self.value = expected, tuple(at), value


class Expect:
    """Annotation metadata: what a field of this type expects, in words, for any type error
    of the field (``Annotated[tuple[...], Expect("a list [x, y, z] ...")]``)."""

    def __init__(self, text: str):
        self.text = text


class Dispatch:
    """Annotation metadata of a field whose schema depends on its value (the
    ``aerodynamics`` section: the schema of its ``model``): ``resolve(raw)`` gives the model
    class that validated ``raw``, or None.  Lets messages walk into the section."""

    def __init__(self, resolve: Callable[[Any], type[BaseModel] | None]):
        self.resolve = resolve


def suggest(name: str, allowed) -> str:
    """The hint for a misspelt key: the known key nearest ``name``, else the known keys.

    Parameters
    ----------
    name : str
        The key as written.
    allowed : iterable of str
        The keys that are known there.

    Returns
    -------
    str
        ``"; did you mean 'altitude'?"`` for a similar spelling or the one key that starts
        with an abbreviation such as 'alt', else ``"; expected one of a, b, c"``, or ``""``.

    Examples
    --------
    >>> suggest("alt", ["speed", "altitude"])
    "; did you mean 'altitude'?"
    >>> suggest("q", ["min", "max"])
    '; expected one of min, max'
    """
    allowed = list(allowed)
    close = difflib.get_close_matches(name, allowed, n=1)
    if not close and len(name) >= 2:
        close = [a for a in allowed if str(a).lower().startswith(name.lower())]
        close = close if len(close) == 1 else []
    if close:
        return f"; did you mean '{close[0]}'?"
    if allowed:
        return f"; expected one of {', '.join(allowed)}"
    return ""


def validate(
    model: type[BaseModel],
    raw: Any,
    *,
    file: str,
    field: str = "",
    context: Mapping | None = None,
    aliases: Mapping[str, str] | None = None,
) -> Any:
    """Validate ``raw`` (a file's mapping, or one section of it) against ``model``.

    Parameters
    ----------
    model : pydantic model class
        The schema (:class:`~flightdyn.io.schema.AircraftSpec`, a section's spec, ...).
    raw : object
        The data as read from the file.
    file : str
        The file name that messages name.
    field : str, optional
        The dotted path of ``raw`` in its file (``"mass"`` for the mass section alone), put
        in front of every field path of the messages.
    context : mapping, optional
        Validation context; ``base_dir``: the folder relative file paths resolve against.
    aliases : mapping, optional
        Field paths written differently in messages (``{"propulsion[0]": "propulsion"}``
        for a single engine written as a mapping).

    Returns
    -------
    model instance
        The validated spec, values in SI.

    Raises
    ------
    InputError
        Naming the file, the field, the value and the expectation of each problem (up to
        :data:`MAX_LINES`); for a single problem its ``field``, ``value`` and ``expected``
        attributes are set.

    Examples
    --------
    >>> from flightdyn.io.schema import ReferenceSpec, validate
    >>> round(validate(ReferenceSpec, {"area": "184 ft^2", "span": "33.4 ft", "chord": "5.7 ft"}, file="x").chord, 4)
    1.7374
    >>> validate(ReferenceSpec, {"area": "184 ft^2", "span": "33.4 ft", "chrod": "5.7 ft"}, file="plane.yaml",
    ...          field="reference")
    Traceback (most recent call last):
    ...
    flightdyn.errors.InputError: plane.yaml: field 'reference.chord' is missing; it is required
    plane.yaml: field 'reference.chrod' is not a known key of 'reference'; did you mean 'chord'?
    """
    try:
        return model.model_validate(raw, context=dict(context or {}))
    except ValidationError as exc:
        raise input_error(exc, model, raw, file=file, field=field, aliases=aliases) from None


def input_error(
    exc: ValidationError,
    model: type[BaseModel],
    raw: Any,
    *,
    file: str,
    field: str = "",
    aliases: Mapping[str, str] | None = None,
) -> InputError:
    """The :class:`~flightdyn.errors.InputError` of a pydantic ``ValidationError`` raised by
    ``model`` on ``raw``; the arguments are those of :func:`validate`."""
    prefix = tuple(p for p in field.replace("]", "").replace("[", ".").split(".") if p) if field else ()
    problems = _merge([_problem(err, model, raw) for err in exc.errors()])
    lines = []
    for loc, kind, value, expected in problems[:MAX_LINES]:
        where = _path(prefix + loc, aliases)
        if kind == "missing":
            lines.append(f"{file}: field '{where}' is missing; it is required{': ' + expected if expected else ''}")
        elif kind == "extra":
            parent = _path(prefix + loc[:-1], aliases)
            lines.append(
                f"{file}: field '{where}' is not a known key{' of ' + repr(parent) if parent else ''}{expected}"
            )
        else:
            lines.append(f"{file}: field '{where}': got {value!r}; expected {expected}")
    if len(problems) > MAX_LINES:
        lines.append(f"... and {len(problems) - MAX_LINES} more problem(s)")
    err = InputError("\n".join(lines), file=file)
    if problems:
        loc, kind, value, expected = problems[0]
        err.field = _path(prefix + loc, aliases)
        err.value = None if kind == "missing" else value
        err.expected = (
            expected
            if kind == "value"
            else "a known key" + expected
            if kind == "extra"
            else "the field, which is required" + (f": {expected}" if expected else "")
        )
    return err


def reraise(exc: ValidationError, at: tuple = ()) -> ValidationError:
    """A ``ValidationError`` with the errors of ``exc`` below ``at``: raised inside a
    validator, pydantic puts them under the validated field (a section validated with its
    own schema, an entry validated with the schema its name selects)."""
    return ValidationError.from_exception_data(
        exc.title,
        [
            InitErrorDetails(
                type=e["type"],
                loc=tuple(at) + tuple(e["loc"]),
                input=e["input"],  # type: ignore[typeddict-item]
                ctx=e.get("ctx", {}),
            )
            for e in exc.errors()
        ],
    )


# --------------------------------------------------------------------------- internals


def _is_tag(part) -> bool:
    """A location part that names a validator or a union branch, not a key."""
    return isinstance(part, str) and (
        part.startswith("function-") or "[" in part or part in ("str", "int", "float", "bool", "list", "dict", "tuple")
    )


def _problem(err, root: type[BaseModel], raw: Any) -> tuple[tuple, str, Any, str]:
    """(location, kind 'missing' / 'extra' / 'value', value, expectation) of one error."""
    loc = tuple(p for p in err["loc"] if not _is_tag(p))
    kind, ctx = err["type"], err.get("ctx") or {}
    found = ctx.get("error")
    if isinstance(found, Problem):
        loc = loc + found.at
        return loc, "value", err.get("input") if found.value is _RAW else found.value, found.expected
    if kind == "missing" and loc and isinstance(loc[-1], int):  # a short list [x, y]: the list is wrong
        told = _metadata(_annotation_at(root, loc[:-1], raw), Expect)
        if told is not None:
            return loc[:-1], "value", err.get("input"), told.text
    if kind == "missing":
        info = _field_info(root, loc, raw)
        return loc, "missing", None, (info.description or "") if info is not None else ""
    if kind == "extra_forbidden":
        owner = _model_at(root, loc[:-1], raw)
        name = str(loc[-1])
        hook = getattr(owner, "unknown_key", None)
        text = hook(name) if hook is not None else None
        if text is not None:
            return loc, "value", err.get("input"), text
        return loc, "extra", None, suggest(name, list(owner.model_fields) if owner is not None else [])
    return loc, "value", err.get("input"), _expected(err, _annotation_at(root, loc, raw))


def _merge(problems: list) -> list:
    """The branches of a union that all failed, as one problem ('a mapping or a text')."""
    out: list = []
    for p in problems:
        if out and p[1] == "value" and out[-1][1] == "value" and out[-1][0] == p[0] and out[-1][2] is p[2]:
            if p[3] not in out[-1][3].split(" or "):
                out[-1] = (p[0], "value", p[2], out[-1][3] + " or " + p[3])
            continue
        out.append(p)
    return out


def _path(loc: tuple, aliases: Mapping[str, str] | None) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else ("." if out else "") + str(part)
    for old, new in (aliases or {}).items():
        if out == old or out.startswith(old + ".") or out.startswith(old + "["):
            out = new + out[len(old) :]
    return out


def _expected(err, annotation) -> str:
    """What a pydantic error expected, in words (not pydantic's own phrasing)."""
    kind, ctx = err["type"], err.get("ctx") or {}
    told = _metadata(annotation, Expect)
    if told is not None and kind != "value_error":
        return told.text
    if kind == "literal_error":
        return f"one of {ctx.get('expected', '')}".replace("'", "")
    if kind in ("too_long", "too_short", "tuple_type", "list_type"):
        return "a list"
    if kind in ("dict_type", "model_type", "model_attributes_type"):
        return "a mapping (key: value lines)"
    if kind == "string_type":
        return "a text string"
    if kind in ("bool_type", "bool_parsing"):
        return "true or false"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        return "a whole number"
    if kind in ("float_type", "float_parsing"):
        return "a number"
    return err["msg"].removeprefix("Value error, ")


def _unwrap(tp, node):
    """The type under Annotated and Optional layers (a dispatching field: the schema that
    validated ``node``)."""
    while True:
        origin = get_origin(tp)
        if origin is Annotated:
            d = _metadata(tp, Dispatch)
            if d is not None:
                return d.resolve(node)
            tp = get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
            if len(args) == 1:
                tp = args[0]
            elif len(models) == 1:
                tp = models[0]
            else:
                return tp
        else:
            return tp


def _metadata(tp, kind):
    """The first metadata of class ``kind`` in the Annotated (and Optional) layers of ``tp``."""
    while tp is not None:
        origin = get_origin(tp)
        if origin is Annotated:
            found = next((m for m in tp.__metadata__ if isinstance(m, kind)), None)
            if found is not None:
                return found
            tp = get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            tp = args[0] if len(args) == 1 else None
        else:
            return None
    return None


def _child(node, part):
    if isinstance(node, Mapping):
        return node.get(part)
    if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
        return node[part]
    return None


def _walk(root, loc: tuple, raw: Any):
    """(annotation at ``loc``, the model that declares it, its FieldInfo) walking the schema
    tree from ``root`` along the raw data; None where the tree has no such place."""
    tp, node, owner, info = root, raw, None, None
    for part in loc:
        t = _unwrap(tp, node)
        if isinstance(t, type) and issubclass(t, BaseModel):
            info = t.model_fields.get(str(part))
            if info is None:
                return None
            owner, tp = t, (Annotated[(info.annotation, *info.metadata)] if info.metadata else info.annotation)
        elif get_origin(t) is dict:
            tp, owner, info = get_args(t)[1], None, None
        elif get_origin(t) in (list, tuple) and isinstance(part, int):
            args = get_args(t)
            if get_origin(t) is tuple and args and args[-1] is not Ellipsis:
                if part >= len(args):
                    return None
                tp = args[part]
            else:
                tp = args[0] if args else Any
            owner, info = None, None
        else:
            return None
        node = _child(node, part)
    return tp, owner, info


def _annotation_at(root, loc, raw):
    found = _walk(root, loc, raw)
    return None if found is None else found[0]


def _field_info(root, loc, raw):
    found = _walk(root, loc, raw)
    return None if found is None else found[2]


def _model_at(root, loc, raw) -> type[BaseModel] | None:
    found = _walk(root, loc, raw) if loc else (root, None, None)
    if found is None:
        return None
    t = _unwrap(found[0], _node_at(raw, loc))
    return t if isinstance(t, type) and issubclass(t, BaseModel) else None


def _node_at(raw, loc):
    node = raw
    for part in loc:
        node = _child(node, part)
    return node
