"""``python -m viscoimpact``: the ``viscoimpact`` command line (:mod:`viscoimpact.cli`)."""

from .cli import main

raise SystemExit(main())
