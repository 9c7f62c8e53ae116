"""The lossless text form (YAML or JSON): :func:`to_text`, :func:`from_text`, reading
against its schema (:mod:`.reader`, ``schemas/text.yaml``) and bit-exact float32 text (:mod:`.floats`)."""

from .form import from_text, to_text
from .reader import TextError

__all__ = ["TextError", "from_text", "to_text"]
