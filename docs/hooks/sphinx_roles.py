"""MkDocs hook: the Sphinx roles of the docstrings (``:func:`flightdyn.simulation.simulate```) as
cross-references of the API reference.

The docstrings name other objects in the numpydoc way, with a role and a dotted path.  Rendered
as Markdown, a role would stay as text in front of the name (":func:" then the code); this
hook turns it into an optional mkdocs-autorefs reference: a link where the name is documented
in the reference and plain code where it is not (a private helper, a name of another
package).  A name without the package's prefix is looked up in the page's module first
(``:class:`MassState``` on the page of ``flightdyn.mass``).  A leading ``~`` (show the last
part only) is honoured.
"""
from __future__ import annotations

import re

ROLE = re.compile(r":(?:func|meth|class|mod|attr|data|obj|exc):<code>(~?)([\w.]+)</code>")
DIRECTIVE = re.compile(r"^::: *([\w.]+)", flags=re.MULTILINE)
#: the module a page documents (its first ``:::`` directive), by page
_MODULE: dict[str, str] = {}


def on_page_markdown(markdown: str, page, **kwargs) -> str:
    m = DIRECTIVE.search(markdown)
    if m:
        _MODULE[page.file.src_uri] = m.group(1)
    return markdown


def on_page_content(html: str, page, **kwargs) -> str:
    module = _MODULE.get(page.file.src_uri)

    def reference(match: re.Match) -> str:
        short, name = match.group(1), match.group(2)
        title = name.rsplit(".", 1)[-1] if short else name
        if module and not name.startswith("flightdyn"):
            # the name in the page's module, or as written where that is not documented
            return (f'<autoref identifier="{module}.{name}" slug="{name}" optional>'
                    f'<code>{title}</code></autoref>')
        return f'<autoref identifier="{name}" optional><code>{title}</code></autoref>'

    return ROLE.sub(reference, html)
