"""Typed, one-line-error access to a TOML table of the spec: what spec/parse.py and the [analysis]
and [economy] readers share (analysis/spec_table.py, economy/spec_table.py).

Every error names the file and the dotted key (``SpecError``).
"""

import math

from ..core.errors import SpecError

REQUIRED = object()


class Reader:
    """Typed access to one TOML table; every error names the dotted key and the file."""

    def __init__(self, table, prefix, where, allowed):
        self.table, self.prefix, self.where = table, prefix, where
        unknown = sorted(set(table) - set(allowed))
        if unknown:
            self.fail(f"unknown key `{self.key(unknown[0])}`; allowed keys in "
                      f"{self.scope()}: {', '.join(allowed)}")

    def scope(self):
        return f"[{self.prefix}]" if self.prefix else "the top level"

    def key(self, name):
        return f"{self.prefix}.{name}" if self.prefix else name

    def fail(self, message):
        raise SpecError(f"{self.where}: {message}")

    def has(self, name):
        return name in self.table

    def raw(self, name, default):
        if name in self.table:
            return self.table[name]
        if default is REQUIRED:
            self.fail(f"missing required key `{self.key(name)}`")
        return default

    def string(self, name, default=None, required=False):
        if not required and name not in self.table:
            return default
        value = self.raw(name, REQUIRED)
        if not isinstance(value, str) or not value.strip():
            self.fail(f"{self.key(name)} must be a non-empty string, got {short_repr(value)}")
        return value

    def choice(self, name, allowed, default=None):
        value = self.raw(name, REQUIRED if default is None else default)
        if value not in allowed:
            self.fail(f"{self.key(name)} must be one of {', '.join(allowed)}; "
                      f"got {short_repr(value)}")
        return value

    def number(self, name, default=None, positive=False, minimum=None, maximum=None,
               required=False):
        value = self.raw(name, REQUIRED if required else default)
        if value is None:
            return None
        if not is_finite(value):
            self.fail(f"{self.key(name)} must be a finite number, got {short_repr(value)}")
        if positive and not value > 0:
            self.fail(f"{self.key(name)} must be positive, got {short_repr(value)}")
        if minimum is not None and value < minimum:
            self.fail(f"{self.key(name)} must be at least {minimum}, got {short_repr(value)}")
        if maximum is not None and value > maximum:
            self.fail(f"{self.key(name)} must be at most {maximum}, got {short_repr(value)}")
        return float(value)

    def integer(self, name, default=None, minimum=1, maximum=None):
        value = self.raw(name, REQUIRED if default is None else default)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            self.fail(f"{self.key(name)} must be an integer >= {minimum}, got {short_repr(value)}")
        if maximum is not None and value > maximum:
            self.fail(f"{self.key(name)} must be at most {maximum}, got {short_repr(value)}")
        return value

    def table_of(self, name, required=False):
        value = self.raw(name, REQUIRED if required else None)
        if value is not None and not isinstance(value, dict):
            self.fail(f"`{self.key(name)}` must be a table ([{self.key(name)}]), "
                      f"got {type(value).__name__}")
        return value


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def is_finite(value):
    """A finite number; an integer beyond the float range (``1`` and 400 zeros) is not one."""
    try:
        return is_number(value) and math.isfinite(value)
    except OverflowError:
        return False


SHOWN_ITEMS = 8


def short_repr(value):
    """repr of a value for a message: a number or text up to 40 characters as it is, a longer
    one cut (a 400-digit integer is ``100000000000...000000 (401 characters)``), a list item by
    item (its first SHOWN_ITEMS), so that no message holds a number nobody can read."""
    if isinstance(value, (list, tuple)):
        items = [short_repr(item) for item in value[:SHOWN_ITEMS]]
        if len(value) > SHOWN_ITEMS:
            items.append(f"... ({len(value)} items)")
        return "[" + ", ".join(items) + "]"
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:12]}...{text[-6:]} ({len(text)} characters)"


def is_point(value, length=3):
    return (isinstance(value, list) and len(value) == length
            and all(is_finite(c) for c in value))
