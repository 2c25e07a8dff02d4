"""A sampler's claims against what its audit measured: holds, fails, or not applicable."""

from __future__ import annotations

from ._checks import CLAIMS, UNIFORM_ALPHA

#: the claims a sampler may make (`samplers.register(claims=)`), one `_checks.Check` each
CLAIM_KEYS = tuple(CLAIMS)

__all__ = ["CLAIM_KEYS", "UNIFORM_ALPHA", "evaluate_claims"]


def evaluate_claims(report, claims):
    """[{"claim", "expected", "measured", "holds"}] for each claim given; "holds" is
    None where the claim does not apply at this n (a net claim at a count that is not
    a power of two) or the report cannot tell (one replicate)."""
    unknown = set(claims) - set(CLAIM_KEYS)
    if unknown:
        raise ValueError(f"claims must be among {CLAIM_KEYS}, got {sorted(unknown)}")
    out = []
    for claim, expected in claims.items():
        measured, holds = CLAIMS[claim].verdict(report, expected)
        out.append({"claim": claim, "expected": expected, "measured": measured,
                    "holds": None if holds is None else bool(holds)})
    return out
