#!/usr/bin/env python3
"""Fits the coefficients of crates/rover-friction/src/tyre/fast_math.rs and prints them.

- atan(t) = t + t z P(z) / Q(z), z = t^2, |t| <= tan(pi/8): a rational of degree (3, 4),
  printed as P and the monic Q, highest power first (the order of the Horner loops);
- sin(a) = a + a z S(z), z = a^2, 0 <= a <= pi/2: a polynomial of degree 7, lowest power first.

Each is fitted for the smallest relative error of the function it approximates (atan(t) or
sin(a)), by least squares on Chebyshev nodes, linearised for the rational
(Sanathanan-Koerner) and reweighted by the error (Lawson) until it approaches the minimax
fit. The printed error is the largest relative error over the nodes in exact arithmetic;
the doubles add their own rounding, which the unit tests of fast_math.rs bound against libm.

Needs mpmath (pip install mpmath); takes about twenty seconds.
"""

from mpmath import cos, fabs, matrix, mp, mpf, pi, polyval, qr_solve, sin, sqrt, tan

mp.dps = 50


def fit(z_max, m, n, f, weight, nodes=300, iterations=60):
    """P (degree m) and Q (degree n, Q(0) = 1), lowest power first, minimising
    max |weight(z) (f(z) - P(z)/Q(z))| over (0, z_max]; and that maximum."""
    zs = [z_max * (1 - cos(pi * (i + mpf(1) / 2) / nodes)) / 2 for i in range(nodes)]
    fs = [f(z) for z in zs]
    ws = [weight(z) for z in zs]
    lawson = [mpf(1)] * nodes
    q_prev = [mpf(1)] * nodes
    best = None
    for it in range(iterations):
        a = matrix(nodes, m + 1 + n)
        b = matrix(nodes, 1)
        for i, z in enumerate(zs):
            s = sqrt(lawson[i]) * ws[i] / q_prev[i]
            for j in range(m + 1):
                a[i, j] = s * z**j
            for j in range(1, n + 1):
                a[i, m + j] = -s * fs[i] * z**j
            b[i] = s * fs[i]
        x, _ = qr_solve(a, b)
        p = [x[j] for j in range(m + 1)]
        q = [mpf(1)] + [x[m + j] for j in range(1, n + 1)]
        errors = []
        for i, z in enumerate(zs):
            q_prev[i] = polyval(q[::-1], z)
            errors.append(fabs(ws[i] * (fs[i] - polyval(p[::-1], z) / q_prev[i])))
        worst = max(errors)
        if best is None or worst < best[0]:
            best = (worst, p, q)
        if it >= 10:
            total = sum(lawson[i] * errors[i] for i in range(nodes))
            lawson = [lawson[i] * errors[i] / total * nodes for i in range(nodes)]
    return best


def show(name, values):
    print(f"{name}: [" + ", ".join(repr(float(v)) for v in values) + "]")


def atan_tail(z):
    t = sqrt(z)
    return (mp.atan(t) / t - 1) / z


def sin_tail(z):
    a = sqrt(z)
    return (sin(a) / a - 1) / z


# The relative error of atan(t) is z (tail - P/Q) to first order; of sin(a), a z (tail - S) / sin(a).
error, p, q = fit(tan(pi / 8) ** 2, 3, 4, atan_tail, lambda z: z)
print(f"atan, degree (3, 4) on |t| <= tan(pi/8): relative error {float(error):.2e}")
show("P (highest power first)", [c / q[-1] for c in reversed(p)])
show("Q, monic (highest power first, without the leading 1)", [c / q[-1] for c in reversed(q[:-1])])

error, s, _ = fit((pi / 2) ** 2, 7, 0, sin_tail, lambda z: z * sqrt(z) / sin(sqrt(z)), nodes=200, iterations=40)
print(f"sin, degree 7 in z on [0, pi/2]: relative error {float(error):.2e}")
show("S (lowest power first)", s)
