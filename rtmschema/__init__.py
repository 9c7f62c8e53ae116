"""rtmschema: a schema-driven codec and validator for RTM animation files."""

from .animation import Animation, Property
from .codec import decode, dump, dumps, load, loads
from .errors import DecodeError, RtmError

__all__ = [
    "Animation",
    "DecodeError",
    "Property",
    "RtmError",
    "decode",
    "dump",
    "dumps",
    "load",
    "loads",
]
__version__ = "0.1.0"
