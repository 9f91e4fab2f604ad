#!/usr/bin/python3
"""Plot docs/images/se3_gaussian_sweep.csv (from build/bench/kinerr_se3_gaussian_sweep) into
docs/images/se3_gaussian_sweep.png: each Gaussian order's covariance error against Monte Carlo,
with the MC noise level, over the joint error size."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

src = sys.argv[1] if len(sys.argv) > 1 else "docs/images/se3_gaussian_sweep.csv"
dst = sys.argv[2] if len(sys.argv) > 2 else "docs/images/se3_gaussian_sweep.png"
rows = list(csv.DictReader(open(src)))
x = [float(r["sd_deg"]) for r in rows]
fig, ax = plt.subplots(figsize=(6.4, 4.0))
ax.loglog(x, [float(r["first"]) for r in rows], "o-", label="first order (adjoint)")
ax.loglog(x, [float(r["second"]) for r in rows], "s-", label="second order (Wang & Chirikjian)")
ax.loglog(x, [float(r["fourth"]) for r in rows], "x--", label="fourth order (Barfoot & Furgale)")
ax.loglog(x, [float(r["mc_noise"]) for r in rows], "k:", label="Monte Carlo noise")
ax.set_xlabel("joint error sd per joint (deg), UR5, all six joints")
ax.set_ylabel("||Sigma - Sigma_MC||_F / ||Sigma_MC||_F")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(dst, dpi=110)
