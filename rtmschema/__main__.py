import os

try:
    from .cli import entry
except KeyboardInterrupt:  # Ctrl-C before the command line handles it
    os._exit(130)

entry()
