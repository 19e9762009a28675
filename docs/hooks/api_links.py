"""MkDocs hook: the links of the API reference's docstrings.

* The Sphinx roles of the docstrings (``:func:`flightdyn.simulation.simulate```) become
  optional mkdocs-autorefs references: a link where the name is documented in the reference,
  plain code where it is not (a private helper, a name of another package).  Rendered as
  Markdown, a role would stay as text in front of the name.  A name without the package's
  prefix is looked up in the page's module first (``:class:`MassState``` on the page of
  ``flightdyn.mass``); a leading ``~`` (show the last part only) is honoured.
* A page of the docs named in a docstring (``docs/turbulence.md``) becomes a link to that
  page; a name that is no page of the site is a warning (an error of ``mkdocs build --strict``).
"""
from __future__ import annotations

import logging
import re

log = logging.getLogger("mkdocs.hooks.api_links")

ROLE = re.compile(r":(?:func|meth|class|mod|attr|data|obj|exc):<code>(~?)([\w.]+)</code>")
DIRECTIVE = re.compile(r"^::: *([\w.]+)", flags=re.MULTILINE)
DOCS_PAGE = re.compile(r"(?<![\w/\"'=.-])docs/([\w/-]+\.md)")
#: the module a page documents (its first ``:::`` directive), by page
_MODULE: dict[str, str] = {}


def on_page_markdown(markdown: str, page, **kwargs) -> str:
    m = DIRECTIVE.search(markdown)
    if m:
        _MODULE[page.file.src_uri] = m.group(1)
    return markdown


def on_page_content(html: str, page, files, **kwargs) -> str:
    module = _MODULE.get(page.file.src_uri)
    if module is None:
        return html

    def reference(match: re.Match) -> str:
        short, name = match.group(1), match.group(2)
        title = name.rsplit(".", 1)[-1] if short else name
        if not name.startswith("flightdyn"):
            # the name in the page's module, or as written where that is not documented
            return (f'<autoref identifier="{module}.{name}" slug="{name}" optional>'
                    f'<code>{title}</code></autoref>')
        return f'<autoref identifier="{name}" optional><code>{title}</code></autoref>'

    def docs_link(match: re.Match) -> str:
        target = files.get_file_from_path(match.group(1))
        if target is None:
            log.warning("%s: a docstring of %s names docs/%s, which is no page of the docs",
                        page.file.src_uri, module, match.group(1))
            return match.group(0)
        return f'<a href="{target.url_relative_to(page.file)}">{match.group(0)}</a>'

    return DOCS_PAGE.sub(docs_link, ROLE.sub(reference, html))
