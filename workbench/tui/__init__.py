"""The Textual workbench: ``workbench tui`` and ``python -m workbench``.

The only package that imports Textual, and only in :mod:`workbench.tui.app`, the panes
and the widgets. The helper modules beside them (``store``, ``jobs``, ``yamledit``,
``formspec``, ``plotdata``, ``export``, ``templates``) are headless, so they import (and
are tested) without a terminal. The app calls the same runner API as the CLI and holds
no physics.
"""
