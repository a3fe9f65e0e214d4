"""``python -m primitives``: the same as the ``primitives`` command."""

from .cli import main

raise SystemExit(main())
