"""``python -m diffipc.verify``: the derivative report (see :func:`diffipc.verify.report`)."""

from . import main

raise SystemExit(main())
