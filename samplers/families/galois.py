"""Finite fields GF(p^r) as addition and multiplication tables, for Bose's arrays."""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def prime_power(q: int) -> tuple[int, int] | None:
    """(p, r) with p prime and p**r == q, or None."""
    if q < 2:
        return None
    p = next(d for d in range(2, q + 1) if q % d == 0)     # the smallest factor is prime
    r, rest = 0, q
    while rest % p == 0:
        rest //= p
        r += 1
    return (p, r) if rest == 1 else None


def _digits(q, p, r):
    """Base-p digits of 0 .. q-1, (q, r), lowest first: the coefficients of the
    polynomial each integer stands for."""
    return (np.arange(q)[:, None] // p ** np.arange(r)[None, :]) % p


def _tables_mod(p, r, modulus):
    """Addition and multiplication tables of GF(p)[x] / modulus (a monic polynomial of
    degree r, given by its r lower coefficients), elements encoded by their digits."""
    q = p**r
    digits = _digits(q, p, r)
    weights = p ** np.arange(r)
    add = ((digits[:, None, :] + digits[None, :, :]) % p) @ weights
    # e * x^k for every element e, as digits: shift the coefficients up, then reduce
    # by x^r = -modulus
    powers = [digits]
    for _ in range(1, r):
        last = powers[-1]
        top = last[:, r - 1]
        shifted = np.concatenate([np.zeros((q, 1), dtype=np.int64), last[:, :-1]], axis=1)
        powers.append((shifted - top[:, None] * np.asarray(modulus)[None, :]) % p)
    # a * b = sum_k b_k (a x^k)
    product = sum(powers[k][:, None, :] * digits[None, :, k, None] for k in range(r)) % p
    return add.astype(np.int64), (product @ weights).astype(np.int64)


@lru_cache(maxsize=None)
def field_tables(q: int) -> tuple[np.ndarray, np.ndarray]:
    """(add, mul), (q, q) integer tables of the field with q elements (q a prime power),
    elements 0 .. q-1 (0 and 1 the field's zero and one; for prime q, arithmetic mod q).

    For q = p^r, r > 1, the first monic polynomial of degree r (in the order of its
    coefficients as a base-p number) whose quotient ring has no zero divisors, that is
    an irreducible one, defines the field.
    """
    p, r = prime_power(q)
    if r == 1:
        levels = np.arange(q)
        return (levels[:, None] + levels[None, :]) % q, (levels[:, None] * levels[None, :]) % q
    for code in range(p**r):
        modulus = _digits(p**r, p, r)[code]
        if modulus[0] == 0:
            continue                                   # divisible by x
        add, mul = _tables_mod(p, r, modulus)
        if np.all(mul[1:, 1:] != 0):
            return add, mul
    raise AssertionError(f"no irreducible polynomial of degree {r} over GF({p})")  # pragma: no cover
