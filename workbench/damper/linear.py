"""The conventional linear pantograph damper (the paper's Fig. 2(a)).

Unidirectional: ``F = C v`` in extension, zero in compression; the paper compares with
``C = 172 kN s/m``. The bidirectional variant damps both strokes.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from workbench.errors import InputError

PAPER_DAMPING = 172e3  # [N s/m], the paper's section 4


@dataclasses.dataclass(frozen=True)
class LinearDampers:
    """A batch of linear dampers: damping coefficients ``C`` [N s/m], shape (n,)."""

    C: np.ndarray
    bidirectional: bool = False
    name: str = "linear"

    def __post_init__(self):
        c = np.atleast_1d(np.asarray(self.C, dtype=float))
        if c.ndim != 1 or not np.all(np.isfinite(c)) or np.any(c < 0):
            raise InputError(f"linear damping coefficient C must be finite and >= 0 N s/m, got {self.C!r}")
        object.__setattr__(self, "C", c)

    def __len__(self) -> int:
        return self.C.shape[0]

    def __getitem__(self, index) -> LinearDampers:
        if isinstance(index, (int, np.integer)):
            index = slice(index, index + 1)
        return dataclasses.replace(self, C=self.C[index])

    def force(self, v) -> np.ndarray:
        """Force [N], positive in tension: ``C v`` (extension only unless bidirectional)."""
        v = np.asarray(v, dtype=float)
        cv = self.C[:, None] * v
        return cv if self.bidirectional else np.where(v > 0, cv, 0.0)


def linear_damper(C: float | np.ndarray = PAPER_DAMPING, *, bidirectional: bool = False) -> LinearDampers:
    """The paper's conventional damper (default ``C = 172 kN s/m``, extension only).

    Parameters
    ----------
    C : float or array_like, shape (n,)
        Damping coefficient(s) [N s/m]; one damper per value. Default: the paper's 172e3.
    bidirectional : bool
        Damp both strokes [-]; default False (``F = C v`` in extension, 0 in compression).

    Returns
    -------
    LinearDampers
        A batch of n linear dampers.

    Raises
    ------
    InputError
        When a coefficient is negative or not finite.

    Notes
    -----
    The paper's Fig. 2(a) and section 4 (C = 172 kN s/m).
    """
    return LinearDampers(C=np.atleast_1d(np.asarray(C, dtype=float)), bidirectional=bidirectional)
