"""The strata a sampler's registered claims guarantee, drawn under its points.

Read from ``samplers.info(name).claims`` (never from the sampler's name), so a new
sampler that registers its claims gets its strata drawn too:

- ``grid: 'balanced'``: the most even ``dim``-factor grid (`samplers.balanced_factors`),
  one point per cell, in any two dimensions;
- ``grid: 'pairs'``: an ``s x s`` grid, ``n = s^2``, in every pair of dimensions
  (orthogonal arrays of strength 2);
- ``t_value: 0`` at ``n = 2^m``: a (0, m, 2)-net in dimensions 0 and 1, drawn as its
  most nearly square elementary intervals (every ``2^-i x 2^-(m-i)`` box holds one);
- ``latin`` (True, or ``'power-of-two'`` at such n): one point per 1/n in each dimension.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.collections import LineCollection

import samplers


@dataclass(frozen=True)
class Strata:
    columns: int = 1          # along the first projected dimension
    rows: int = 1             # along the second
    latin: bool = False       # one point per 1/n interval in each of the two dimensions
    claim: str = ""           # the claim it comes from, for titles

    def draw(self, ax, n, color="tab:blue"):
        # one LineCollection per kind of line: an artist per line made the gallery slow
        def lines(cuts):
            cuts = np.asarray(cuts, float)
            vertical = [((t, 0.0), (t, 1.0)) for t in cuts]
            horizontal = [((0.0, t), (1.0, t)) for t in cuts]
            return vertical, horizontal

        if self.latin and n <= 64:
            vertical, horizontal = lines(np.arange(1, n) / n)
            ax.add_collection(LineCollection(vertical + horizontal, colors="0.8", lw=0.4),
                              autolim=False)
        vertical, _ = lines(np.arange(1, self.columns) / self.columns)
        _, horizontal = lines(np.arange(1, self.rows) / self.rows)
        if vertical or horizontal:
            ax.add_collection(LineCollection(vertical + horizontal, colors=color, lw=0.8),
                              autolim=False)

def guaranteed_strata(name, n, dims=(0, 1), dim=None):
    """The `Strata` that sampler ``name``'s claims guarantee for ``n`` points, projected on
    ``dims`` of a ``dim``-dimensional pattern (default: the sampler's own dimension)."""
    info = samplers.info(name)
    claims = info.claims
    dim = info.default_dim if dim is None else dim
    power_of_two = n > 0 and n & (n - 1) == 0
    latin = claims.get("latin") is True or (claims.get("latin") == "power-of-two" and power_of_two)
    columns, rows, grid = _claimed_grid(claims, n, dims, dim)
    parts = [grid] if grid else []
    if latin:
        parts.append("Latin")
    lattice = claims.get("lattice")
    if lattice is True or (lattice == "rules" and (power_of_two or (
            dim == 2 and samplers.fibonacci_index(n) is not None))):
        parts.append("a rank-1 lattice")            # a structure, not strata: no lines drawn
    return Strata(columns, rows, latin, ", ".join(parts))


def _claimed_grid(claims, n, dims, dim):
    """(columns, rows, its caption or None) of the cells the claims guarantee one point
    in, on ``dims``: a balanced grid, an s x s grid in every pair, or a base-2 net's
    most even elementary intervals."""
    grid = claims.get("grid")
    if grid == "balanced":
        factors = samplers.balanced_factors(n, dim)
        columns, rows = factors[dims[0]], factors[dims[1]]
        return columns, rows, f"{columns} x {rows} grid"
    if grid == "pairs":
        side = int(round(n ** 0.5))
        return (side, side, f"{side} x {side} in every pair") if side * side == n else (1, 1, None)
    if claims.get("t_value") == 0 and n > 0 and n & (n - 1) == 0 and tuple(dims) == (0, 1):
        m = n.bit_length() - 1
        return 2 ** ((m + 1) // 2), 2 ** (m // 2), f"(0, {m}, 2)-net"
    return 1, 1, None
