"""Sphinx helpers for the `primitives` docs: API pages from ``__all__``, example links, order.

Three pieces, kept out of ``conf.py`` so that it stays a list of settings:

- :func:`write_api_pages` writes ``api/<module>.rst`` for every documented package from its
  ``__all__`` before autosummary runs, so a name added to ``__all__`` appears in the reference
  without anyone editing the docs (and a name without a docstring fails the strict build through
  numpydoc's GL08 check).
- the ``:example:`` role links a gallery script by file stem (``:example:`plot_rhythmic```);
  a script that does not exist is a warning, i.e. an error under ``-W`` (unless
  ``PRIMITIVES_DOCS_ALLOW_MISSING_EXAMPLES=1``, for a build while examples are being written).
- :class:`ExampleOrder` orders the gallery: the paper's examples in the paper's order, then the
  examples beyond the paper.
"""

from __future__ import annotations

import importlib
import inspect
import os
import types
from pathlib import Path

from docutils import nodes
from sphinx.addnodes import pending_xref
from sphinx.util import logging

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parent.parent
EXAMPLES = DOCS.parent / "examples"

#: The packages with a page in the API reference, in reading order.
API_MODULES = [
    "primitives",
    "primitives.actions",
    "primitives.trajectory",
    "primitives.rotations",
    "primitives.robots",
    "primitives.eda",
    "primitives.dmp",
    "primitives.promp",
    "primitives.demonstrations",
    "primitives.control",
    "primitives.paper",
    "primitives.learn",
    "primitives.plotting",
    "primitives.native",
]

#: The paper's examples (issue 7's gallery names), in the paper's order.
PAPER_EXAMPLES = [
    "plot_joint_discrete",
    "plot_task_discrete",
    "plot_unexpected_contact",
    "plot_obstacle_avoidance",
    "plot_rhythmic",
    "plot_discrete_rhythmic",
    "plot_sequencing",
    "plot_redundancy",
    "plot_pose",
]


# --- API pages ------------------------------------------------------------------------------
def _kind(obj: object) -> str:
    if isinstance(obj, types.ModuleType):
        return "Modules"
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return "Exceptions"
    if inspect.isclass(obj):
        return "Classes"
    if callable(obj):
        return "Functions"
    return "Constants"


_ORDER = ["Classes", "Functions", "Constants", "Exceptions", "Modules"]


def _page(modname: str, seen: dict[int, str]) -> str:
    mod = importlib.import_module(modname)
    names = [n for n in getattr(mod, "__all__", []) if not n.startswith("__")]
    groups: dict[str, list[str]] = {}
    elsewhere: list[tuple[str, str]] = []
    for name in names:
        obj = getattr(mod, name)
        if isinstance(obj, types.ModuleType) and obj.__name__ in API_MODULES:
            continue  # a subpackage with its own page
        key = id(obj)
        if key in seen and not isinstance(obj, (int, float, str, tuple, dict)):
            elsewhere.append((name, seen[key]))  # re-exported: link to where it is documented
            continue
        seen[key] = f"{modname}.{name}"
        groups.setdefault(_kind(obj), []).append(name)

    title = f"``{modname}``"
    lines = [
        ".. This page is written by docs/_ext/primitives_docs.py from the module's __all__;",
        "   edits are overwritten.",
        "",
        title,
        "=" * len(title),
        "",
        f".. automodule:: {modname}",
        "   :no-members:",
        "",
        f".. currentmodule:: {modname}",
        "",
    ]
    if not names:
        lines += [".. note::", "", "   This package exports no public names yet.", ""]
    for kind in _ORDER:
        if kind not in groups:
            continue
        lines += [kind, "-" * len(kind), "", ".. autosummary::", "   :toctree: generated/",
                  "   :nosignatures:"]
        if kind == "Classes" or kind == "Exceptions":
            lines.append("   :template: class.rst")
        elif kind == "Modules":
            lines.append("   :template: module.rst")
        elif kind == "Functions":
            lines.append("   :template: function.rst")
        lines.append("")
        lines += [f"   {name}" for name in groups[kind]]
        lines.append("")
    if elsewhere:
        lines += ["Also exported here", "------------------", ""]
        lines += [f"- ``{name}``: see :obj:`{target}`" for name, target in elsewhere]
        lines.append("")
    return "\n".join(lines)


def write_api_pages(app: object | None = None, config: object | None = None) -> None:
    """Write ``docs/api/<module>.rst`` for each of :data:`API_MODULES` (only when changed)."""
    out = DOCS / "api"
    out.mkdir(exist_ok=True)
    seen: dict[int, str] = {}
    for modname in API_MODULES:
        text = _page(modname, seen)
        path = out / f"{modname}.rst"
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


# --- the :example: role ---------------------------------------------------------------------
def example_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    """``:example:`plot_rhythmic``` or ``:example:`title <plot_rhythmic>```: a gallery link."""
    title, _, target = text.partition(" <")
    if target:
        target = target.rstrip(">")
    else:
        title, target = "", text
    stem = target.strip().removesuffix(".py")
    found = sorted(EXAMPLES.rglob(f"{stem}.py"))  # examples/paper/, examples/beyond/, ...
    if not found:
        if os.environ.get("PRIMITIVES_DOCS_ALLOW_MISSING_EXAMPLES") == "1":
            return [nodes.literal(rawtext, stem)], []  # while the examples are being written
        msg = inliner.reporter.warning(
            f"gallery example examples/{stem}.py does not exist", line=lineno)
        return [nodes.literal(rawtext, stem)], [msg]
    rel = found[0].relative_to(EXAMPLES).with_suffix("").as_posix().replace("/", "_")
    ref = f"sphx_glr_auto_examples_{rel}.py"
    node = pending_xref(rawtext, refdomain="std", reftype="ref", reftarget=ref,
                        refexplicit=bool(title), refwarn=True)
    node += nodes.inline(rawtext, title or stem)
    return [node], []


# --- gallery order --------------------------------------------------------------------------
class ExampleOrder:
    """Sort key for sphinx-gallery: the paper's examples in order, then the rest by name."""

    def __init__(self, src_dir: str) -> None:
        self.src_dir = src_dir

    def __call__(self, filename: str) -> tuple[int, str]:
        stem = os.path.splitext(os.path.basename(filename))[0]
        if stem in PAPER_EXAMPLES:
            return (PAPER_EXAMPLES.index(stem), stem)
        return (len(PAPER_EXAMPLES), stem)

    def __repr__(self) -> str:  # a stable repr keeps Sphinx's config cache valid
        return "ExampleOrder"


# --- autodoc adjustments ----------------------------------------------------------------------
def public_bases(app, name, obj, options, bases: list) -> None:
    """Show public ancestors instead of private helper bases (``_RunError``, ``_Polynomial``)."""
    out: list = []
    todo = list(bases)
    while todo:
        b = todo.pop(0)
        private_module = any(part.startswith("_") for part in
                             getattr(b, "__module__", "").split("."))
        if (getattr(b, "__name__", "").startswith("_") or private_module) and b is not object:
            todo[:0] = [x for x in b.__bases__ if x is not object]
        elif b not in out:
            out.append(b)
    # only private bases (DMP, the robot models): say "object" rather than an empty "Bases:"
    bases[:] = out or [object]


_SECTIONS = {"Parameters", "Returns", "Yields", "Receives", "Other Parameters", "Raises",
             "Warns", "Warnings", "See Also", "Notes", "References", "Examples", "Attributes",
             "Methods", "Signals"}


def _is_header(lines: list[str], k: int) -> bool:
    return (k + 1 < len(lines) and lines[k].strip() in _SECTIONS
            and set(lines[k + 1].strip()) == {"-"})


def signals_section(app, what, name, obj, options, lines: list[str]) -> None:
    """Move a numpydoc ``Signals`` section into a rubric of the extended summary.

    numpydoc knows no such section and would drop it; as a rubric before the first section it
    is rendered as written.
    """
    starts = [k for k in range(len(lines)) if _is_header(lines, k)]
    sig = [k for k in starts if lines[k].strip() == "Signals"]
    if not sig:
        return
    i = sig[0]
    end = next((k for k in starts if k > i), len(lines))
    body = lines[i + 2:end]
    del lines[i:end]
    first = next((k for k in range(len(lines)) if _is_header(lines, k)), len(lines))
    block = [".. rubric:: Signals", "", *body]
    if block[-1].strip():
        block.append("")
    lines[first:first] = block


def keep_abstract_private(app, what, name, obj, skip, options):
    """Document private *abstract* methods: they are the contract for subclasses."""
    if name.startswith("_") and not name.startswith("__") and getattr(
            obj, "__isabstractmethod__", False):
        return False
    return None


def resolve_reexported(app, env, node, contnode):
    """Resolve ``primitives.actions.Action.bind`` to the documented ``primitives.Action.bind``.

    Docstrings name objects by the module that defines them; the reference documents them
    where users import them from. Autodoc's ``:canonical:`` maps class names, not their
    members, so a reference to a member is retried with one or two module parts dropped.
    """
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"]
    domain = env.get_domain("py")
    mod = node.get("py:module")
    cls = node.get("py:class")
    names = [target]
    if mod:
        names += [f"{mod}.{cls}.{target}"] if cls else []
        names.append(f"{mod}.{target}")
    for name in names:
        parts = name.split(".")
        alts = [parts[:i] + parts[i + 1:] for i in range(1, len(parts) - 1)]
        alts += [parts[:i] + parts[i + 2:] for i in range(1, len(parts) - 2)]
        for alt in (".".join(a) for a in alts):
            if alt in domain.objects:
                return domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"],
                                           alt, node, contnode)
    return None


def setup(app):
    """Register the role and the API-page writer (before Sphinx lists the source files)."""
    app.add_role("example", example_role)
    app.connect("autodoc-process-bases", public_bases)
    app.connect("autodoc-process-docstring", signals_section, priority=400)  # before numpydoc
    app.connect("autodoc-skip-member", keep_abstract_private)
    app.connect("missing-reference", resolve_reexported)
    app.connect("config-inited", write_api_pages)  # before Sphinx lists the sources
    return {"parallel_read_safe": True, "parallel_write_safe": True}
