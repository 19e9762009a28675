"""Bundled example files, addressable by name anywhere a file is accepted.

``navion-textbook`` is ``navion_textbook.yaml`` in this folder; any YAML or AVL file here
is an example.  The first comment line of a YAML file (``# description``) is its summary.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError

HERE = Path(__file__).parent
_SUFFIXES = (".yaml", ".yml", ".avl")


def list_examples() -> dict[str, tuple[Path, str]]:
    """name -> (path, one-line description)."""
    out: dict[str, tuple[Path, str]] = {}
    for p in sorted(HERE.iterdir()):
        if p.suffix in _SUFFIXES:
            desc = ""
            with p.open(encoding="utf-8") as fh:
                first = fh.readline().strip()
            if first.startswith("#"):
                desc = first.lstrip("#").strip()
            name = p.stem.replace("_", "-")
            if p.suffix == ".avl":
                name = f"{name}.avl" if (HERE / f"{p.stem}.yaml").exists() else name
            out[name] = (p, desc)
    return out


def resolve(name_or_path: str | Path, *, kind: str = "file") -> Path:
    """A path for a file name or the name of a bundled example; clear error if neither."""
    p = Path(name_or_path)
    if p.exists():
        return p
    examples = list_examples()
    key = str(name_or_path).replace("_", "-")
    if key in examples:
        return examples[key][0]
    raise InputError(
        f"{name_or_path}: no such {kind} and no bundled example of that name "
        f"(examples: {', '.join(examples) or 'none'})"
    )
