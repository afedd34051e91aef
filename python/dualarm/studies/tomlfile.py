"""Reading the TOML files of scenarios and studies, with errors that name the file, the line and the key.

The standard TOML reader reports the line of a syntax error but keeps no positions for a
well-formed document, so the line of a key found wrong later is looked up in the text: the key's
line inside its table (the n-th of an array of tables such as ``[[case]]``).
"""

from __future__ import annotations

import re

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")


class FileError(ValueError):
    """A scenario or study file that cannot be used: where, which key, and why."""

    def __init__(self, path, line: int | None, key: str | None, message: str):
        where = f"{path}:{line}" if line else str(path)
        super().__init__(f"{where}: {key}: {message}" if key else f"{where}: {message}")
        self.path, self.line, self.key = path, line, key


def _unquote(part: str) -> str:
    return part.strip().strip('"').strip("'")


class Document:
    """A parsed TOML file and its text, to say on which line a key stands."""

    def __init__(self, path):
        self.path = path
        with open(path, "rb") as f:
            raw = f.read()
        try:
            self.data = tomllib.loads(raw.decode("utf-8"))
        except tomllib.TOMLDecodeError as e:
            line = getattr(e, "lineno", None) or _line_in(str(e))
            raise FileError(path, line, None, f"not valid TOML: {e}") from None
        self.lines = raw.decode("utf-8").splitlines()

    def line_of(self, table: str, key: str | None = None, nth: int = 0) -> int | None:
        """The line (from 1) of `key` in `table` ("" for the top level, dotted for sub-tables),
        in the `nth` array-of-tables entry its first part names; of the table's header when
        `key` is None or not found."""
        current, counts, header = "", {}, None
        for number, text in enumerate(self.lines, 1):
            if m := _HEADER.match(text):
                current = ".".join(_unquote(p) for p in m[2].split("."))
                first = current.split(".")[0]
                if m[1] == "[[":
                    counts[first] = counts.get(first, -1) + 1
                if current == table and counts.get(first, 0) == nth:
                    header = number
                continue
            first = current.split(".")[0]
            if current == table and counts.get(first, 0) == nth and key is not None:
                name = text.split("=", 1)[0] if "=" in text else None
                if name is not None and _unquote(name) == key:
                    return number
        return header

    def error(self, table: str, key: str | None, message: str, nth: int = 0) -> FileError:
        where = f"{table}.{key}" if table and key else (key or table or None)
        return FileError(self.path, self.line_of(table, key, nth), where, message)


def _line_in(message: str) -> int | None:
    m = re.search(r"line (\d+)", message)
    return int(m[1]) if m else None
