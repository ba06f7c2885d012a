"""One error type whose message is printed as a single line, the exit codes, and how a tool ends."""

import sys

EXIT_FAILED_JOBS = 1
EXIT_USAGE = 2


class SweepError(Exception):
    """A problem the user can fix; the message names the file (and line) it concerns."""

    def __init__(self, message, exit_code=EXIT_USAGE):
        super().__init__(message)
        self.exit_code = exit_code


def run_tool(tool, command, args, kept_on_interrupt):
    """Run a tool's command the way every swicp tool ends: a SweepError becomes one line on stderr and
    its exit code, Ctrl-C says what was kept (130, as a shell reports SIGINT)."""
    try:
        return command(args)
    except SweepError as error:
        print(f"{tool}: {error}", file=sys.stderr)
        return error.exit_code
    except KeyboardInterrupt:
        print(f"{tool}: interrupted; {kept_on_interrupt}", file=sys.stderr)
        return 130
