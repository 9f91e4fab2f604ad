#!/usr/bin/python3
"""Reference values of the Wigner small-d function d^l_{mn}(beta) for tests/test_so3_wigner.cpp.

d^l_{mn}(beta) = <l m| exp(-i beta J_y) |l n> by the explicit (Wigner) sum
  sum_s (-1)^(m-n+s) sqrt((l+m)!(l-m)!(l+n)!(l-n)!) / ((l+n-s)! s! (m-n+s)! (l-m-s)!)
        cos(beta/2)^(2l+n-m-2s) sin(beta/2)^(m-n+2s),
evaluated in mpmath at 110 significant digits (the terms reach ~4^l = 1e77 at l = 128 while the
sum is O(1), so ~80 digits cancel) and checked against a second evaluation at 140 digits.
The betas are doubles, converted exactly (mpf(float)), so the C++ side evaluates at the same
point. Output: tests/data/wigner_d_reference.csv with l, m, n, beta (17 digits, exact round
trip) and d (20 significant digits). Run: /usr/bin/python3 scripts/generate_wigner_reference.py
"""
import csv
import os
import random

import mpmath

DEGREES = [0, 1, 2, 3, 7, 16, 31, 64, 100, 128]
BETAS = [0.25, 1.0, 1.5707963267948966, 2.5, 3.0]
PAIRS_PER_CASE = 24


def small_d(l, m, n, beta, fact):
    half = beta / 2
    c, s_ = mpmath.cos(half), mpmath.sin(half)
    total = mpmath.mpf(0)
    pref = mpmath.sqrt(fact[l + m] * fact[l - m] * fact[l + n] * fact[l - n])
    for s in range(max(0, n - m), min(l + n, l - m) + 1):
        den = fact[l + n - s] * fact[s] * fact[m - n + s] * fact[l - m - s]
        term = pref / den * c ** (2 * l + n - m - 2 * s) * s_ ** (m - n + 2 * s)
        total += -term if (m - n + s) % 2 else term
    return total


def evaluate(dps, cases):
    with mpmath.workdps(dps):
        fact = [mpmath.mpf(mpmath.factorial(k)) for k in range(2 * max(DEGREES) + 2)]
        return [small_d(l, m, n, mpmath.mpf(b), fact) for (l, m, n, b) in cases]


def main():
    rng = random.Random(20261219)
    cases = []
    for l in DEGREES:
        for b in BETAS:
            pairs = {(l, l), (l, -l), (-l, l), (-l, -l), (l, 0), (0, l), (0, 0)}
            while len(pairs) < min(PAIRS_PER_CASE, (2 * l + 1) ** 2):
                pairs.add((rng.randint(-l, l), rng.randint(-l, l)))
            cases += [(l, m, n, b) for (m, n) in sorted(pairs)]
    values = evaluate(110, cases)
    check = evaluate(140, cases)
    for v, w in zip(values, check):
        assert abs(v - w) < mpmath.mpf(10) ** -40, (v, w)
    out = os.path.join(os.path.dirname(__file__), "..", "tests", "data", "wigner_d_reference.csv")
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["l", "m", "n", "beta", "d"])
        for (l, m, n, b), v in zip(cases, values):
            w.writerow([l, m, n, repr(b), mpmath.nstr(v, 20, min_fixed=0, max_fixed=0)])


if __name__ == "__main__":
    main()
