#!/opt/peers/mitsuba/bin/python
"""Per-pixel statistical test of a render against a reference, accounting
for the render's noise (as Mitsuba's own render tests do, with replicas
instead of a variance image).

Usage: pixel-test.py REFERENCE.exr RENDER_1.exr RENDER_2.exr ...
           [--ref-spp-ratio R [--ref-noise OTHER_1.exr OTHER_2.exr ...]]
           [--alpha A]

The renders are K independent renders of the same scene (different seeds).
Per pixel and channel: the mean of the K renders, its standard error
s/sqrt(K), and z = (mean - reference) / standard error, with the
reference's own noise added: its variance is the per-pixel variance of
single renders divided by R (reference spp / those renders' spp). By
default those renders are the tested ones; --ref-noise gives renders made
the way the reference was (its renderer and sampler, at 1/R of its spp).
That matters at edges: a renderer whose pixel positions are stratified has
far less noise there than one that samples them independently, so its own
variance would understate an independently sampled reference's.

Prints the share of |z| above 3 and 4 against what a normal distribution
gives, the mean of z^2 (1 if the estimator is unbiased and the noise model
right), and the global verdict at level alpha: Holm-Bonferroni's first
step, smallest p times the number of tests below alpha, on the two-sided
p-values of t-statistics with min(K, K_ref) - 1 degrees of freedom (the
conservative choice for the Welch statistic). Exits 1 when the test
rejects.

Needs numpy and OpenEXR (the Mitsuba peer's venv has both).
"""
import argparse
import math
import sys

import numpy as np
import OpenEXR


def read(path):
    with OpenEXR.File(path) as f:
        ch = f.channels()
        if "RGB" in ch:
            return np.asarray(ch["RGB"].pixels, dtype=np.float64)[..., :3]
        return np.stack([np.asarray(ch[c].pixels, dtype=np.float64) for c in "RGB"], axis=-1)


def t_sf(t, dof):
    """Survival function of Student's t (two-sided p = 2 * sf(|t|)), by the
    regularized incomplete beta function (continued fraction)."""
    x = dof / (dof + t * t)
    return 0.5 * betainc(dof / 2.0, 0.5, x)


def betainc(a, b, x):
    # Numerical Recipes' continued fraction, vectorized.
    x = np.clip(x, 1e-300, 1.0)
    lbeta = math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b)
    front = np.exp(np.log(x) * a + np.log1p(-np.minimum(x, 1 - 1e-16)) * b - lbeta) / a
    f = np.ones_like(x)
    c = np.ones_like(x)
    d = np.zeros_like(x)
    for i in range(200):
        m = i // 2
        if i == 0:
            num = 1.0
        elif i % 2 == 0:
            num = (m * (b - m) * x) / ((a + 2 * m - 1) * (a + 2 * m))
        else:
            num = -((a + m) * (a + b + m) * x) / ((a + 2 * m) * (a + 2 * m + 1))
        d = 1.0 + num * d
        d = np.where(np.abs(d) < 1e-30, 1e-30, d)
        d = 1.0 / d
        c = 1.0 + num / c
        c = np.where(np.abs(c) < 1e-30, 1e-30, c)
        f = f * c * d
    return np.clip(front * (f - 1.0), 0.0, 1.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("renders", nargs="+")
    ap.add_argument("--alpha", type=float, default=0.01)
    ap.add_argument("--ref-spp-ratio", type=float, default=0.0)
    ap.add_argument("--ref-noise", nargs="+", default=None)
    a = ap.parse_args()
    ref = read(a.reference)
    runs = np.stack([read(p) for p in a.renders])
    k = runs.shape[0]
    if k < 3:
        sys.exit("need at least 3 renders")
    if a.ref_noise and a.ref_spp_ratio <= 0:
        sys.exit("--ref-noise needs --ref-spp-ratio")
    mean = runs.mean(axis=0)
    var = runs.var(axis=0, ddof=1) / k
    dof = k - 1
    if a.ref_spp_ratio > 0:
        others = np.stack([read(p) for p in a.ref_noise]) if a.ref_noise else runs
        if others.shape[0] < 3:
            sys.exit("need at least 3 renders for the reference's noise")
        var = var + others.var(axis=0, ddof=1) / a.ref_spp_ratio
        dof = min(dof, others.shape[0] - 1)
    ok = var > 0
    z = np.where(ok, (mean - ref) / np.sqrt(np.where(ok, var, 1)), 0.0)[ok]
    n = z.size
    p = np.clip(2.0 * t_sf(np.abs(z), dof), 0, 1)
    order = np.sort(p)
    reject = bool(order[0] * n < a.alpha)
    share = lambda s: float(np.mean(np.abs(z) > s))
    print(f"pixels x channels tested: {n} (K = {k} renders, {dof} degrees of freedom)")
    print(f"|z| > 3: {share(3):.4%}   (normal: 0.27%, t({dof}): {float(np.mean(2 * t_sf(np.full(1, 3.0), dof))):.2%})")
    print(f"|z| > 4: {share(4):.4%}   (normal: 0.0063%)")
    print(f"mean z^2: {float(np.mean(z * z)):.3f}   (t({dof}) expects at most {dof / (dof - 2):.3f})")
    print(f"mean z: {float(np.mean(z)):+.4f}   (standard error {1 / math.sqrt(n):.4f})")
    print(f"smallest p: {float(order[0]):.3g} (x {n} tests = {float(order[0]) * n:.3g}); Holm-Bonferroni at alpha {a.alpha}: {'REJECT' if reject else 'pass'}")
    sys.exit(1 if reject else 0)


if __name__ == "__main__":
    main()
