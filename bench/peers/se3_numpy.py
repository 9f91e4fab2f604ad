#!/usr/bin/python3
"""Vectorised numpy peer of bench_se3_sampling.cpp: UR5 (Universal Robots' DH table), wrapped
normal joint errors (sd 0.01 rad), 10^7 end poses in chunks of 10^6, each chunk as (N, 4, 4)
arrays multiplied with np.matmul. Prints samples per second and the mean tool x as a check.

Usage: /usr/bin/python3 bench/peers/se3_numpy.py [samples]"""
import sys
import time

import numpy as np

A = [0, -0.425, -0.39225, 0, 0, 0]
D = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
ALPHA = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]
Q = [0.3, -1.2, 1.4, -0.8, 1.1, 0.4]


def fixed(a, alpha, d):
    """Tz(d) Tx(a) Rx(alpha) of a standard DH row."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    return np.array([[1, 0, 0, a], [0, ca, -sa, 0], [0, sa, ca, d], [0, 0, 0, 1.0]])


def chunk(rng, n):
    t = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
    for k in range(6):
        theta = Q[k] + 0.01 * rng.standard_normal(n)
        c, s = np.cos(theta), np.sin(theta)
        rz = np.zeros((n, 4, 4))
        rz[:, 0, 0] = c
        rz[:, 0, 1] = -s
        rz[:, 1, 0] = s
        rz[:, 1, 1] = c
        rz[:, 2, 2] = 1
        rz[:, 3, 3] = 1
        t = t @ rz @ fixed(A[k], ALPHA[k], D[k])
    return t


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000_000
    rng = np.random.default_rng(42)
    size = 1_000_000
    start = time.perf_counter()
    total = 0.0
    done = 0
    while done < n:
        m = min(size, n - done)
        total += chunk(rng, m)[:, 0, 3].sum()
        done += m
    elapsed = time.perf_counter() - start
    print(f"numpy: {n} samples in {elapsed:.3f} s ({n / elapsed:.3e} /s), mean x {total / n:.6f}")


if __name__ == "__main__":
    main()
