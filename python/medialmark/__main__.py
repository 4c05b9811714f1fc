"""``python -m medialmark``: the same as the ``medialmark`` command."""

from medialmark.cli import main

raise SystemExit(main())
