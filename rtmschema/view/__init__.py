"""Pictures of an animation: a pose as a stick figure, an animated preview, curves.

They need matplotlib and pillow (``pip install 'rtmschema[plot]'``), which only
this package imports, and only when a picture is asked for: ``check`` and
``load`` never pay for them. :mod:`.geometry` says what is drawn (no
matplotlib); :mod:`.draw` draws it.
"""

from __future__ import annotations

from ..errors import RtmError


class MissingExtra(RtmError, ImportError):
    """matplotlib or pillow is not installed."""

    def __init__(self, missing: str) -> None:
        super().__init__(f"pictures need matplotlib and pillow ({missing} is not installed): "
                         "pip install 'rtmschema[plot]'")
