"""Fail if a built page would fetch anything from the internet when it is viewed.

Usage: ``python docs/_ext/check_offline.py docs/_build/html``.

Checked: ``<script src>``, ``<link href>`` (stylesheets, fonts, preloads, icons), ``<img src>``,
``<iframe src>``, ``<source src>`` and ``<video>/<audio>`` in every HTML page, and ``url(...)``
and ``@import`` in every CSS file, for absolute ``http(s)://`` or protocol-relative ``//``
addresses. Plain hyperlinks (``<a href>``) are navigation, not assets, and are allowed.
Also checked: the local MathJax that ``conf.py`` points to exists in the build.
"""

from __future__ import annotations

import re
import sys
from html.parser import HTMLParser
from pathlib import Path

REMOTE = re.compile(r"^\s*(https?:)?//", re.I)
ASSET_ATTRS = {"script": "src", "img": "src", "iframe": "src", "source": "src", "video": "src",
               "audio": "src", "embed": "src", "link": "href"}


class _Assets(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.remote: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        want = ASSET_ATTRS.get(tag)
        if want is None:
            return
        a = dict(attrs)
        if tag == "link" and (a.get("rel") or "") in ("canonical", "alternate", "next", "prev"):
            return
        value = a.get(want) or ""
        if REMOTE.match(value):
            self.remote.append(f"<{tag} {want}={value!r}>")
        for v in (a.get("srcset") or "").split(","):
            if REMOTE.match(v):
                self.remote.append(f"<{tag} srcset={v.strip()!r}>")


def main(root: str) -> int:
    base = Path(root)
    problems: list[str] = []
    pages = sorted(base.rglob("*.html"))
    for page in pages:
        parser = _Assets()
        parser.feed(page.read_text(encoding="utf-8", errors="replace"))
        problems += [f"{page.relative_to(base)}: {r}" for r in parser.remote]
    css_url = re.compile(r"""(url\(\s*['"]?|@import\s+['"])\s*((https?:)?//[^'")\s]+)""", re.I)
    for css in sorted(base.rglob("*.css")):
        for m in css_url.finditer(css.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{css.relative_to(base)}: {m.group(2)}")
    if not (base / "_static" / "mathjax" / "tex-chtml.js").is_file():
        problems.append("_static/mathjax/tex-chtml.js is missing (local MathJax)")
    if problems:
        print(f"{len(problems)} asset(s) would be fetched from the internet at view time:")
        print("\n".join(f"  {p}" for p in problems))
        return 1
    print(f"offline check: {len(pages)} pages, no remote assets")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "docs/_build/html"))
