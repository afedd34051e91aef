"""`python -m dualarm`: the command line (`cli`), the same as the `dualarm` console script; without a command it runs the paper's scenario."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main(prog_name="python -m dualarm"))
