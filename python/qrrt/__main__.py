"""``python -m qrrt ARGS``: the ``qrrt`` command line, in this interpreter's process."""

import sys


def main() -> int:
    """Run the command line on ``sys.argv`` and return its exit status."""
    from . import _qrrt

    return _qrrt.cli_main(["qrrt", *sys.argv[1:]])


if __name__ == "__main__":
    sys.exit(main())
