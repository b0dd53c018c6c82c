"""``python3 -m basereact.reports NAME ARGS...``: prints report NAME's markdown.

Exit 2 with a message on stderr when NAME is unknown or the input is missing or holds no runs.
"""

import importlib
import sys

from . import REPORTS
from .common import BadInput

USAGE = ("usage: python3 -m basereact.reports NAME ARGS...\n"
         "NAME: " + ", ".join(REPORTS) + "\n"
         "(python3 -m basereact.reports NAME -h: the report's own arguments)")


def main(argv):
    """Runs report argv[0] on argv[1:]; returns the exit code."""
    if not argv or argv[0] in ("-h", "--help"):
        print(USAGE, file=sys.stderr)
        return 0 if argv else 2
    name = argv[0].replace("_", "-")
    if name not in REPORTS:
        print(f"basereact.reports: unknown report {argv[0]!r}\n{USAGE}", file=sys.stderr)
        return 2
    module = importlib.import_module(f".{REPORTS[name]}", __package__)
    if argv[1:2] in (["-h"], ["--help"]) and not hasattr(module, "argparse"):
        print(module.__doc__, file=sys.stderr)
        return 0
    try:
        return module.main(argv[1:])
    except BadInput as e:
        print(f"basereact.reports {name}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
