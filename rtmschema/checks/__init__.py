"""Checking: the :class:`~.checker.Checker`, the rules (:mod:`.rules`), what they report
(:mod:`.diagnostics`) and the report formats (:mod:`.report`: text, JSON, SARIF, a module each)."""
