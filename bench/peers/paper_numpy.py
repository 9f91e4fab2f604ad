#!/usr/bin/python3
"""Peer: the paper's computation as a competent numpy/scipy user would write it, timed in-process
next to kinerr's own in-process benchmark on the same grid.

Computation (docs/conventions.md): three unit links at theta0 = 30 deg, eq. 9 wrapped normals
(c_n = exp(-n^2 sigma2)), |m|, |n| <= 10, p_k = 0.2 k (k = 1..300), position marginal p(r, phi) on the
200 x 360 polar grid r_j = (j + 1/2) 0.016, phi_l = 2 pi l / 360. Vectorised: Bessel tables from
scipy.special.jv on whole arrays, the chain product with matmul, the syntheses with einsum/matmul;
it uses the same Hermitian symmetry as kinerr (only n >= 0 summed) so the comparison is fair.

Usage: /usr/bin/python3 bench/peers/paper_numpy.py [--kinerr-bench build/bench/kinerr_bench]
        [--check DENSITY.npy]
Prints the peer's median time, kinerr's medians (if the benchmark binary is given) and the ratios.
A second, faster peer (paper_marginal_recurrence) takes J_0 and J_1 from scipy.special.j0/j1 and
the higher orders from the forward recurrence where it is stable, jv only where it is not; it is
timed and checked against the first one.
"""
import argparse
import json
import subprocess
import sys
import time

import numpy as np
from scipy.special import j0, j1, jv

M = 10
L = 1.0
THETA0 = np.pi / 6
P = 0.2 * np.arange(1, 301)
MU = 0.2 * P  # weights of the paper's rule for int h(p) p dp
R = (np.arange(200) + 0.5) * 0.016
PHI = 2 * np.pi * np.arange(360) / 360


def link_bessel():
    """J_j(p_k L) for j = -2M..2M, shape (P, 4M + 1)."""
    return jv(np.arange(-2 * M, 2 * M + 1)[None, :], P[:, None] * L)


def bessel_orders_jv(x, top):
    """J_0..J_top(x) for an array x, shape (top + 1,) + x.shape, from scipy.special.jv on the whole
    array (the issue's recipe)."""
    n = np.arange(0, top + 1).reshape((top + 1,) + (1,) * x.ndim)
    return jv(n, x[None])


def bessel_orders_recurrence(x, top):
    """J_0..J_top(x) for an array x >= 0, shape (top + 1,) + x.shape: J_0 and J_1 from
    scipy.special.j0/j1 (about 30 ns a value here, against 0.4 us for jv), the forward recurrence
    J_{n+1} = (2n/x) J_n - J_{n-1} wherever it is stable (n < x), jv only for the entries with
    n >= x. What a numpy user who has profiled the plain version would write."""
    out = np.empty((top + 1,) + x.shape)
    out[0] = j0(x)
    if top >= 1:
        out[1] = j1(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        two_over_x = 2.0 / x
        for n in range(1, top):
            out[n + 1] = n * two_over_x * out[n] - out[n - 1]
    for n in range(2, top + 1):
        unstable = x <= n  # the recurrence loses accuracy from about n = x on
        if unstable.any():
            out[n][unstable] = jv(n, x[unstable])
    return out


def paper_marginal(sigma2, synthesis_bessel=bessel_orders_jv):
    """The paper's marginal on the polar grid; synthesis_bessel(x, M) gives the synthesis' table."""
    n = np.arange(-M, M + 1)
    k = n[:, None] - n[None, :]  # m - n
    c = np.exp(-(n ** 2) * sigma2) * np.exp(1j * n * THETA0)
    # eq. 9: rho_mn(p) = i^(n-m) J_{m-n}(p L) e^{i n theta0} c_n, for all p at once: (P, d, d),
    # from the 4M + 1 distinct orders m - n (the matrix is Toeplitz in them)
    link = (1j ** (-k))[None] * link_bessel()[:, k + 2 * M] * c[None, None, :]
    row = (link @ link @ link)[:, M, :]  # row m = 0 of the chain product, (P, d)
    nn = np.arange(0, M + 1)
    # F_n(r) = sum_k mu_k row_k,n J_{-n}(p_k r), n >= 0, J_{-n} = (-1)^n J_n
    bessel = synthesis_bessel(R[:, None] * P[None, :], M)  # (M+1, R, P)
    weighted = row[:, M:] * MU[:, None] * ((-1.0) ** nn)[None, :]
    a = np.einsum("nrp,pn->rn", bessel, weighted) * (1j ** (-nn))[None, :]
    angular = np.exp(-1j * np.outer(nn, PHI))  # (M+1, Phi)
    scale = np.where(nn == 0, 1.0, 2.0)[None, :]
    return ((a * scale) @ angular).real / (2 * np.pi)  # (R, Phi)


def paper_marginal_recurrence(sigma2):
    """paper_marginal with the synthesis' Bessel table from bessel_orders_recurrence."""
    return paper_marginal(sigma2, bessel_orders_recurrence)


def median_time(fn, repeats):
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def kinerr_medians(binary):
    out = subprocess.run(
        [binary, "--benchmark_filter=BM_PaperPolarMarginal", "--benchmark_format=json",
         "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
        check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            medians[b["run_name"]] = b["real_time"] * unit
    return medians


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinerr-bench", help="path of kinerr_bench")
    parser.add_argument("--check", help="kinerr's polar density .npy for the same case (sigma2 0.1)")
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()

    peer = median_time(lambda: paper_marginal(0.1), args.repeats)
    print(f"numpy/scipy peer, paper marginal on 200x360 polar grid: median {peer * 1e3:.2f} ms")
    fast = median_time(lambda: paper_marginal_recurrence(0.1), args.repeats)
    agreement = np.abs(paper_marginal_recurrence(0.1) - paper_marginal(0.1)).max() / np.abs(
        paper_marginal(0.1)).max()
    print(f"numpy/scipy peer with j0/j1 and the forward recurrence: median {fast * 1e3:.2f} ms "
          f"(agrees with the jv peer to {agreement:.1e})")
    if agreement > 1e-10:
        sys.exit("the two peers disagree")
    if args.check:
        ours = np.load(args.check)
        theirs = paper_marginal(0.1)
        diff = np.abs(ours - theirs).max() / np.abs(theirs).max()
        print(f"max |kinerr - peer| / max|peer| = {diff:.2e}")
        if diff > 1e-10:
            sys.exit("kinerr and the peer disagree")
    if args.kinerr_bench:
        for name, seconds in sorted(kinerr_medians(args.kinerr_bench).items()):
            print(f"kinerr {name}: median {seconds * 1e3:.3f} ms  ({peer / seconds:.1f}x faster than "
                  f"the jv peer, {fast / seconds:.1f}x faster than the recurrence peer)")


if __name__ == "__main__":
    main()
