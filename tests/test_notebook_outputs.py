"""The docs extension that copies a gallery page's outputs into its notebook."""

from __future__ import annotations

import base64
import json
import sys
from pathlib import Path

DOCS_EXT = Path(__file__).resolve().parent.parent / "docs" / "_ext"
sys.path.insert(0, str(DOCS_EXT))

import notebook_outputs  # noqa: E402

PAGE = """\
.. code-block:: Python

    print("hello")


.. rst-class:: sphx-glr-script-out

 .. code-block:: none

    hello
    world



.. code-block:: Python

    plt.plot([1, 2])



.. image-sg:: /auto_examples/images/a.png
   :alt: a
   :class: sphx-glr-single-img


.. code-block:: Python

    x = 1

"""


def test_each_code_cell_gets_the_output_its_block_printed_and_drew(tmp_path: Path) -> None:
    png = b"\x89PNG\r\n\x1a\nfake"
    (tmp_path / "auto_examples" / "images").mkdir(parents=True)
    (tmp_path / "auto_examples" / "images" / "a.png").write_bytes(png)
    outputs = notebook_outputs.block_outputs(PAGE, tmp_path)
    assert [[o["output_type"] for o in b] for b in outputs] == [["stream"], ["display_data"], []]
    assert outputs[0][0]["text"] == "hello\nworld\n"
    assert base64.b64decode(outputs[1][0]["data"]["image/png"]) == png
    nb = {"cells": [{"cell_type": "markdown", "source": "x"}]
          + [{"cell_type": "code", "source": "", "outputs": [], "execution_count": None}] * 3,
          "metadata": {}, "nbformat": 4, "nbformat_minor": 2}
    path = tmp_path / "page.ipynb"
    path.write_text(json.dumps(nb))
    assert notebook_outputs.fill(path, outputs)
    cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
    assert cells[0]["outputs"][0]["text"] == "hello\nworld\n"
    assert [c["execution_count"] for c in cells] == [1, 2, 3]
    assert not notebook_outputs.fill(path, outputs[:2])   # a mismatch is refused, not guessed
