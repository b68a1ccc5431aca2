"""Time-step algorithms. Each solver has `prepare(state)` and `step(state, dt)`."""

from .wcsph import WCSPH


def make_solver(case, scene):
    if case.solver.scheme == "wcsph":
        return WCSPH(case, scene)
    from ..errors import CaseError
    raise CaseError(f"solver '{case.solver.scheme}' is not available yet in this version "
                    "(only 'wcsph')", path="solver.scheme")
