"""`python -m dualarm`: the command line (`cli`); without a command it runs the paper's scenario."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
