"""Errors that reach the user as one line.

Anything raised as a HiprlError is printed by the command-line entry points
as `hiprl: error: <message>` without a traceback: the message must name the
problem and, where there is one, the fix.
"""


class HiprlError(Exception):
    """Base of the errors hiprl reports to its user in one line."""


class ConfigError(HiprlError, ValueError):
    """A configuration value is invalid, unknown or refers to something missing."""
