#!/usr/bin/python3
"""Writes tests/data/bessel_reference.csv: J_n(x) at 50 significant digits from mpmath.

Run with Debian's interpreter (it has mpmath):  /usr/bin/python3 scripts/generate_bessel_reference.py

Every argument is a double (an integer times a power of two), printed with repr() so that
strtod reads back the same double; mpmath evaluates at that exact binary value. Each value is
computed at 50 and at 60 digits and the two must agree to 1e-30 relative, so a row is never
silently wrong. Rows whose value is below 1e-300 in magnitude are left out (they are not normal
doubles); the C++ tests cover underflow separately.

Columns: regime, order n, argument x, J_n(x) to 20 significant digits. Regimes:
  small       x <= 1 with all selected orders (includes x << n)
  decay       n well above x (J_n falls off super-exponentially), x > 1
  transition  x = n + t (n/2)^(1/3), |t| <= 4 (the turning point, Airy regime)
  oscillatory x well above n, up to 1e5
  zero        the double nearest a zero of J_n (and neighbours 1/64 away), large zeros included
  random      x log-uniform in [2^-10, 1e5], n uniform in 0..120 (fixed seed)
  fitted      8 <= x < 25 with n <= x: J_0, J_1 from the fits of src/bessel_fit.hpp, then the
              forward recurrence
"""
import os
import random

import mpmath

ORDERS = [0, 1, 2, 3, 4, 5, 7, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 120]


def to_double(v, bits):
    """v rounded to a double with at most `bits` significant bits (exact in binary)."""
    m, e = mpmath.frexp(mpmath.mpf(v))
    scaled = int(mpmath.nint(m * 2**bits))
    return float(mpmath.ldexp(scaled, e - bits))


def reference(n, x):
    with mpmath.workdps(50):
        a = mpmath.besselj(n, mpmath.mpf(x))
    with mpmath.workdps(60):
        b = mpmath.besselj(n, mpmath.mpf(x))
    if b != 0 and abs(a - b) > mpmath.mpf(10) ** -30 * abs(b):
        raise RuntimeError(f"mpmath disagrees with itself at n={n}, x={x!r}")
    return b


def main():
    rows = []

    def add(regime, n, x):
        rows.append((regime, n, float(x)))

    # Small arguments, every selected order (x << n for the high orders).
    for x in [2.0**-10, 2.0**-8, 2.0**-6, 2.0**-4, 0.125, 0.25, 0.375, 0.5, 0.75, 1.0]:
        for n in ORDERS:
            add("small", n, x)
    # n well above x > 1.
    for x in [1.5, 2.0, 3.0, 5.0, 8.0, 12.5, 20.0, 31.25, 50.0, 70.0]:
        for n in ORDERS:
            if n >= 1.5 * x + 5:
                add("decay", n, x)
    # Turning point x ~ n.
    for n in [1, 2, 5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 120]:
        width = (n / 2.0) ** (1.0 / 3.0)
        for i in range(-16, 17):
            x = n + 0.25 * i * width
            if x > 0:
                add("transition", n, to_double(x, 24))
    # Large arguments, x well above n.
    for x in [25.0, 25.5, 30.0, 40.0, 64.0, 100.0, 137.5, 200.0, 500.0, 1000.0, 4096.0, 10000.0,
              31415.9265, 65536.0, 99999.5, 100000.0]:
        for n in ORDERS:
            if x >= 1.5 * n + 5:
                add("oscillatory", n, to_double(x, 40))
    # Near zeros, including large ones (x up to ~1e5).
    for n in [0, 1, 2, 5, 10, 20, 40, 80, 120]:
        for s in [1, 2, 3, 5, 10, 30, 100, 1000, 10000, 31000]:
            with mpmath.workdps(40):
                z = mpmath.besseljzero(n, s)
            if z > 1.0e5:
                continue
            x = float(z)  # nearest double
            add("zero", n, x)
            add("zero", n, x - 1.0 / 64)
            add("zero", n, x + 1.0 / 64)
    # Random cover of the whole range.
    rng = random.Random(20240601)
    for _ in range(1500):
        x = to_double(2.0 ** rng.uniform(-10.0, 16.6), 30)
        add("random", rng.randint(0, 120), x)
    # The library's hot range: x in [0, 200] on a 1/64 grid, orders up to 40.
    for _ in range(700):
        x = rng.randint(1, 200 * 64) / 64.0
        add("random", rng.randint(0, 40), x)

    # Where J_0 and J_1 come from the polynomial fits of src/bessel_fit.hpp (8 <= x < 25) and the
    # forward recurrence takes every order up to x; both ends of the range included. A separate
    # generator, so that the rows above stay as they were.
    fit_rng = random.Random(20261215)
    for x in [8.0, 8.0 + 2.0**-40, 12.0, 16.0, 20.0, 25.0 - 2.0**-40]:
        for n in [0, 1, 2, 5, 7]:
            add("fitted", n, x)
    for _ in range(400):
        x = to_double(fit_rng.uniform(8.0, 25.0), 40)
        add("fitted", fit_rng.randint(0, int(x)), x)

    out_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data",
                            "bessel_reference.csv")
    kept = 0
    lines = []
    for regime, n, x in rows:
        v = reference(n, x)
        if v == 0 or abs(v) < mpmath.mpf(10) ** -300:
            continue
        lines.append(f"{regime},{n},{x!r},{mpmath.nstr(v, 20, min_fixed=1, max_fixed=0)}\n")
        kept += 1
    with open(out_path, "w") as f:
        f.write("# J_n(x) reference values for kinerr's Bessel tests.\n")
        f.write("# Generated by scripts/generate_bessel_reference.py with mpmath "
                f"{mpmath.__version__} at 50 digits (checked against 60 digits).\n")
        f.write("# x is an exact double (repr round-trips); J rounded to 20 significant digits.\n")
        f.write("# Rows with |J| < 1e-300 are omitted.\n")
        f.write("regime,n,x,j\n")
        f.writelines(lines)
    print(f"wrote {kept} rows to {os.path.normpath(out_path)}")


if __name__ == "__main__":
    main()
