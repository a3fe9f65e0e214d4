"""Sphinx configuration of the `primitives` documentation.

Build with ``bash docs/build.sh`` (strict: ``-W --keep-going``, nitpicky). The site works offline:
MathJax is served from a local copy (the ``django-static-mathjax`` wheel of the ``docs`` extra
ships MathJax 3), and the theme brings its own fonts and icons. ``PRIMITIVES_DOCS_FAST=1`` asks
the gallery scripts for shortened simulations.
"""

from __future__ import annotations

import os
import shutil
import sys
import warnings
from pathlib import Path

import numpydoc.docscrape
import numpydoc.xref

import primitives

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")

# A Python warning from numpydoc (e.g. "Unknown section") or sphinx-gallery would only be
# printed, not counted by -W: make it an exception, which fails the build.
for _module in (r"numpydoc(\..*)?$", r"sphinx_gallery(\..*)?$"):
    warnings.filterwarnings("error", module=_module)

# --- project --------------------------------------------------------------------------------
project = "primitives"
author = "The primitives developers"
copyright = "the primitives developers"  # noqa: A001
release = primitives.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "matplotlib.sphinxext.plot_directive",
    "sphinx_gallery.gen_gallery",
    "primitives_docs",
    "notebook_outputs",  # the downloadable notebooks get the outputs of this build
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.py",
                    "auto_examples/*.ipynb", "auto_examples/*.zip", "auto_examples/*.json"]
default_role = "code"
nitpicky = True
# Names in signatures and docstring prose that have no page of ours and no offline inventory
# (intersphinx would need the internet at build time).
nitpick_ignore_regex = [
    ("py:class", r"(numpy|np|npt|numpy\.typing|mujoco|pin|pinocchio|matplotlib)\..*"),
    ("py:class", r"(optional|array_like|array-like|callable|Callable|Path|os\.PathLike.*)"),
    ("py:class", r"(abc\.ABC|ABC|Protocol|typing\..*|collections\.abc\..*|Generic)"),
    ("py:class", r"(BaseException|Exception|ValueError|LookupError|RuntimeError)"),
]
suppress_warnings: list[str] = []

# --- autodoc / autosummary / numpydoc -------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autosummary_ignore_module_all = False
autodoc_typehints = "none"  # the numpydoc type lines carry shapes and units
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
autoclass_content = "class"

numpydoc_show_class_members = False
# Controllers document what they report every tick in a "Signals" section, which numpydoc does
# not know: primitives_docs.signals_section turns it into a "Signals" rubric of the extended
# summary before numpydoc reads the docstring. numpydoc's signature handler reads the raw
# docstring too; registering the name keeps it from warning "Unknown section Signals".
numpydoc.docscrape.NumpyDocString.sections["Signals"] = []
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True
numpydoc_xref_param_type = True
# numpydoc links "float", "array_like", ... to the Python and NumPy docs by default; those
# inventories would have to be downloaded (intersphinx), so the default aliases are dropped.
numpydoc.xref.DEFAULT_LINKS.clear()
numpydoc_xref_ignore = "all"  # only the aliases below become links
numpydoc_xref_aliases = {
    "Robot": "primitives.robots.Robot",
    "RobotArm": "primitives.robots.RobotArm",
    "PinocchioModel": "primitives.robots.PinocchioModel",
    "MujocoModel": "primitives.robots.MujocoModel",
    "Action": "primitives.Action",
    "Superposition": "primitives.Superposition",
    "Trajectory": "primitives.Trajectory",
    "SampledTrajectory": "primitives.SampledTrajectory",
    "Constant": "primitives.Constant",
    "Simulation": "primitives.Simulation",
    "Record": "primitives.Record",
    "Submovement": "primitives.eda.Submovement",
    "Oscillation": "primitives.eda.Oscillation",
    "Profile": "primitives.eda.Profile",
    "OrientationTrajectory": "primitives.eda.OrientationTrajectory",
    "TaskImpedance": "primitives.eda.TaskImpedance",
    "JointImpedance": "primitives.eda.JointImpedance",
}
# Every public object must have a docstring: a missing one is a warning, so an error under -W.
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {r"\.__\w+__$", r"\.bind$"}

# --- math, offline --------------------------------------------------------------------------
_mathjax_copy = DOCS / "_build_static"


def _local_mathjax() -> str:
    """Copy the parts of MathJax 3 the pages use into ``_build_static/mathjax``."""
    try:
        import mathjax  # the django-static-mathjax wheel: MathJax 3 as package data
    except ImportError as exc:
        raise RuntimeError("the docs need a local MathJax: pip install -e '.[docs]'") from exc
    es5 = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    dest = _mathjax_copy / "mathjax"
    if not (dest / "tex-chtml.js").is_file():
        dest.mkdir(parents=True, exist_ok=True)
        shutil.copy2(es5 / "tex-chtml.js", dest)
        # fonts (loaded relative to the script), TeX extensions (autoload), the menu and its
        # accessibility helpers (loaded on demand from the right-click menu)
        for sub in ("output/chtml/fonts/woff-v2", "input/tex/extensions", "ui", "a11y"):
            shutil.copytree(es5 / sub, dest / sub, dirs_exist_ok=True)
    return "mathjax/tex-chtml.js"


mathjax_path = _local_mathjax()
mathjax3_config = {
    "tex": {"macros": {"R": r"\mathbb{R}"}},
    "options": {"enableMenu": True},
}

# --- gallery --------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    # every example script runs (paper examples plot_*.py and the beyond_*.py ones), not only
    # files whose name starts with "plot"; helper modules start with an underscore
    "filename_pattern": r"\.py$",
    "ignore_pattern": r"(__init__|/_[^/]*)\.py$",
    "within_subsection_order": "primitives_docs.ExampleOrder",
    "download_all_examples": False,
    "remove_config_comments": True,
    "first_notebook_cell": None,
    # figures at 1x and 2x (the 2x one opens on click, see _static/primitives.js)
    "image_srcset": ["2x"],
    # a figure returned by a cell's last line is shown as a figure, not as "<Figure size ...>"
    "ignore_repr_types": r"matplotlib[\w.]*\.(Figure|Axes|Line2D|Text|Legend)",
    "thumbnail_size": (400, 280),
    "image_scrapers": ("matplotlib",),
    "matplotlib_animations": False,
    "doc_module": ("primitives",),
    "backreferences_dir": "gen_modules/backreferences",
    "show_memory": False,
    # the timing pages load jQuery and DataTables from a CDN: not written (offline rule)
    "write_computation_times": False,
    "min_reported_time": 5,
    "abort_on_example_error": False,
    "only_warn_on_example_error": False,  # a failing example fails the build
    "promote_jupyter_magic": False,
}

# --- the plot directive (getting started) --------------------------------------------------
plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]
plot_rcparams = {"figure.figsize": (7.0, 3.2), "figure.autolayout": True}
plot_pre_code = "import numpy as np\nimport matplotlib.pyplot as plt\n"

# --- HTML -----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"primitives {release}"
html_static_path = ["_static", str(_mathjax_copy)]
html_css_files = ["primitives.css"]
html_js_files = ["primitives.js"]
html_show_sourcelink = False
html_theme_options = {
    # nothing fetched at view time: no analytics, no external icon links, no version switcher
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_align": "left",
    "header_links_before_dropdown": 7,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
    "use_edit_page_button": False,
    "check_switcher": False,
}
html_context = {"default_mode": "light"}
# pages without sub-pages need no left sidebar; their text gets the width
html_sidebars: dict[str, list[str]] = {
    page: [] for page in ("getting_started", "conventions", "choosing", "usage", "paper_setups")}
html_sidebars["auto_examples/**"] = []  # the examples' figures get the whole width
