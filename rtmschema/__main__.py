import signal
import sys

# Ctrl-C is held back while the command line is imported; main() lets it through.
signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})

from .cli import main  # noqa: E402

sys.exit(main())
