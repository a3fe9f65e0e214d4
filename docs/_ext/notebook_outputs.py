"""Give the gallery's downloadable notebooks the outputs of the build that made the pages.

sphinx-gallery writes each example's notebook with code and text only. It executes the script
once, for the page, and the page's reST lists each code block's printed output and figures.
When the build has finished, this extension copies those outputs into the notebooks: a
``stream`` output with the printed text and a ``display_data`` output per figure (PNG, base64),
after the code cell that produced them. The notebooks (in ``auto_examples/`` and in the HTML
``_downloads/``) then open with the same results as the page, without being run again.

A notebook whose code cells do not match its page's code blocks one for one is reported as a
warning (an error in the strict build), so a change in sphinx-gallery's output cannot silently
produce notebooks without outputs.
"""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path
from typing import Any

from sphinx.util import logging

logger = logging.getLogger(__name__)

_IMAGE = re.compile(r"^\s*(?:\* )?\s*\.\. image-sg:: (/\S+\.png)")


def block_outputs(rst: str, srcdir: Path) -> list[list[dict[str, Any]]]:
    """The outputs of each code block of a sphinx-gallery page, in order."""
    blocks: list[list[dict[str, Any]]] = []
    lines = rst.splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith(".. code-block:: Python"):
            blocks.append([])
        elif blocks and line.strip() == ".. rst-class:: sphx-glr-script-out":
            # " .. code-block:: none", a blank line, then the text indented by four spaces
            j = k + 1
            while j < len(lines) and "code-block:: none" not in lines[j]:
                j += 1
            j += 1
            text: list[str] = []
            while j < len(lines) and (not lines[j].strip() or lines[j].startswith("    ")):
                text.append(lines[j][4:])
                j += 1
            out = "\n".join(text).strip("\n")
            if out:
                blocks[-1].append({"output_type": "stream", "name": "stdout", "text": out + "\n"})
            k = j
            continue
        elif blocks and (m := _IMAGE.match(line)):
            png = (srcdir / m.group(1).lstrip("/")).read_bytes()
            blocks[-1].append({"output_type": "display_data", "metadata": {},
                               "data": {"image/png": base64.b64encode(png).decode("ascii"),
                                        "text/plain": ["<Figure>"]}})
        k += 1
    return blocks


def fill(notebook: Path, outputs: list[list[dict[str, Any]]]) -> bool:
    """Write ``outputs`` into the code cells of ``notebook``; False if they do not match."""
    nb = json.loads(notebook.read_text())
    cells = [c for c in nb["cells"] if c["cell_type"] == "code"]
    if len(cells) != len(outputs):
        return False
    for n, (cell, out) in enumerate(zip(cells, outputs), start=1):
        cell["outputs"] = out
        cell["execution_count"] = n
    notebook.write_text(json.dumps(nb, indent=1) + "\n")
    return True


def add_outputs(app: Any, exception: BaseException | None) -> None:
    """``build-finished``: fill every gallery notebook, in the sources and in ``_downloads``."""
    if exception is not None or app.builder.format != "html":
        return
    srcdir = Path(app.srcdir)
    downloads = list((Path(app.outdir) / "_downloads").rglob("*.ipynb"))
    for notebook in sorted((srcdir / "auto_examples").rglob("*.ipynb")):
        page = notebook.with_suffix(".rst")
        if not page.is_file():
            continue
        outputs = block_outputs(page.read_text(), srcdir)
        copies = [notebook] + [d for d in downloads if d.name == notebook.name]
        for target in copies:
            if not fill(target, outputs):
                logger.warning(f"{target}: its code cells do not match the code blocks of "
                               f"{page.name}; no outputs written")


def setup(app: Any) -> dict[str, Any]:
    app.connect("build-finished", add_outputs)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
