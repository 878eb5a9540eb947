"""The entry points' conventions: the paths written, one per line, on stdout; exit status 0 on
success, 2 on bad input (one line on stderr naming the file and, for a CSV, the 1-based line
number), 1 on any other failure (one line on stderr, naming the innermost frame in scripts/).
"""

import os
import sys
import traceback

from .errors import InputError, SetupError

# scripts/, which holds the entry points and this package.
SCRIPTS_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def internal_error_line(prog, error):
    """One line for an unexpected failure, naming the innermost frame in these scripts."""
    frames = [f for f in traceback.extract_tb(error.__traceback__)
              if os.path.abspath(f.filename).startswith(SCRIPTS_DIR + os.sep)]
    where = f" at {os.path.relpath(frames[-1].filename, SCRIPTS_DIR)}:{frames[-1].lineno}" \
        if frames else ""
    text = " ".join(str(error).split())
    return f"{prog}: internal error{where}: {type(error).__name__}: {text}"


def run_main(prog, usage, arguments_ok, body, argv):
    """Runs body(args) with the exit-status and one-line-error conventions above."""
    args = argv[1:]
    if not arguments_ok(len(args)):
        print(f"{prog}: usage: {usage}", file=sys.stderr)
        return 2
    try:
        for path in body(args):
            print(path)
    except InputError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    except SetupError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # noqa: BLE001  (anything else is a bug: report it on one line)
        print(internal_error_line(prog, e), file=sys.stderr)
        return 1
    return 0
