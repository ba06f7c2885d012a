"""One error type whose message is printed as a single line, and the exit codes."""

EXIT_FAILED_JOBS = 1
EXIT_USAGE = 2


class SweepError(Exception):
    """A problem the user can fix; the message names the file (and line) it concerns."""

    def __init__(self, message, exit_code=EXIT_USAGE):
        super().__init__(message)
        self.exit_code = exit_code
