"""The error of a bad setting or data file, found before any job."""

from __future__ import annotations


class ConfigError(ValueError):
    """A bad setting or data file, found before any job; the message names the key."""
