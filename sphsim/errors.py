"""Error types the CLI turns into messages and exit codes (0 done, 1 run failed, 2 bad input)."""


def _one_line(text: str) -> str:
    """Escape line breaks and other control characters (from keys or values of a case file)
    so that an error is always one line: `error: <source>:<line>, key '<path>': <message>`."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


class CaseError(Exception):
    """Bad input: a case file, an override or a result file that cannot be used. Exit code 2."""

    exit_code = 2

    def __init__(self, message: str, *, path: str | None = None, line: int | None = None,
                 source: str | None = None):
        self.message = message
        self.path = path
        self.line = line
        self.source = source
        super().__init__(self.format())

    def format(self) -> str:
        where = []
        if self.source:
            where.append(str(self.source) + (f":{self.line}" if self.line else ""))
        if self.path:
            where.append(f"key '{self.path}'")
        prefix = ", ".join(where)
        return _one_line(f"{prefix}: {self.message}" if prefix else str(self.message))


class RunFailed(Exception):
    """A run that started but had to stop (blow-up, solver failure). Exit code 1."""

    exit_code = 1
