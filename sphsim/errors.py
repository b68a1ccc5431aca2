"""Error types the CLI turns into messages and exit codes (0 done, 1 run failed, 2 bad input)."""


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
        return f"{prefix}: {self.message}" if prefix else self.message


class RunFailed(Exception):
    """A run that started but had to stop (blow-up, solver failure). Exit code 1."""

    exit_code = 1
