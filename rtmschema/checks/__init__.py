"""Checking: the :class:`~.checker.Checker`, the rules (:mod:`.rules`), what they report
(:mod:`.diagnostics`) and the report formats (:mod:`.report` for text and JSON, :mod:`.sarif`)."""
