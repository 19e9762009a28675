"""The API reference (docs/api/, mkdocs.yml) names modules that exist, so a module moved or
renamed without its page fails here and not only in CI's `mkdocs build --strict`."""

import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
API = ROOT / "docs" / "api"
DIRECTIVE = re.compile(r"^::: *([\w.]+)", flags=re.MULTILINE)


def _directives():
    out = []
    for page in sorted(API.glob("*.md")):
        out += [(page.name, name) for name in DIRECTIVE.findall(page.read_text(encoding="utf-8"))]
    return out


def test_every_api_page_is_in_the_navigation():
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    pages = {p.name for p in API.glob("*.md")}
    assert pages and pages == set(re.findall(r"\bapi/([\w-]+\.md)\b", nav))


@pytest.mark.parametrize("page, name", _directives(), ids=lambda v: str(v))
def test_api_page_names_a_module_with_a_docstring(page, name):
    module = importlib.import_module(name)
    doc = (module.__doc__ or "").strip()
    assert doc, f"docs/api/{page}: {name} has no module docstring (the page opens with it)"
