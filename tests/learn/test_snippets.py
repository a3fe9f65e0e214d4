"""The two snippets of the "Learning by trial" page are the usage page's snippets 8 and 9.

``docs/usage_learning.rst`` is their single executed source (``tests/test_usage_learning.py``
runs them, the Ray one on a real local Ray in a subprocess); the concept page shows the same
code. Running them twice would double the suite's longest learning runs, so here they are only
checked to be the same, character for character: an edit to one page fails until the other
follows.
"""

from __future__ import annotations

import re
from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"
PATTERN = r"\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)"


def _snippets(page: str) -> list[str]:
    text = (DOCS / page).read_text()
    return [re.sub(r"^   ", "", b, flags=re.M) for b in re.findall(PATTERN, text)]


def test_the_concept_page_shows_the_usage_pages_learning_snippets_verbatim() -> None:
    concept = _snippets("concepts/learning.rst")
    usage = _snippets("usage_learning.rst")  # snippets 7, 8, 9, 10
    assert len(concept) == 2 and len(usage) == 4
    assert "pm.learn.optimize" in concept[0] and 'executor="ray"' in concept[1]
    assert concept == usage[1:3]
