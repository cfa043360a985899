"""The harness's errors: a user's mistake, or an FMU's failure."""


class HarnessError(Exception):
    """Base of the harness's errors."""


class UserError(HarnessError, ValueError):
    """A bad system file, name or value: a one-line message, no traceback."""


class FMUCallError(HarnessError):
    """An FMU call failed; the message carries what the FMU logged."""
