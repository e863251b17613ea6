"""What the scripts in tools/plot share as command-line programs: errors are one line on
stderr with exit status 2, never a traceback (argparse usage errors, the scripts' own
UserError, an interrupt, anything unexpected)."""
import argparse
import sys


class UserError(Exception):
    """A user-facing error: printed as one line, exit status 2."""


def parser(label, **kwargs):
    """An ArgumentParser whose usage errors print `LABEL: error: … (see --help)`, exit 2."""

    class _Parser(argparse.ArgumentParser):
        def error(self, message):
            self.exit(2, f"{label}: error: {message} (see --help)\n")

    return _Parser(**kwargs)


def main(prog, parse_args, run, argv, subject):
    """Parses argv, runs; returns the exit status (0, or 2 after a one-line error).
    subject(args) names what an unexpected error concerns (the input file or folder)."""
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        run(args)
    except UserError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - the contract is one line, no traceback
        msg = str(e).splitlines()[0] if str(e) else ""
        print(f"{prog}: error: {subject(args)}: unexpected {type(e).__name__}: {msg}",
              file=sys.stderr)
        return 2
    return 0
