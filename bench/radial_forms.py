#!/usr/bin/python3
"""The radial model's form on its own: fits candidate forms of Omega~(r) and Upsilon~(r) to the
exact samples of one radial line (bench/radial_lines), the line through each receiver, and
reports what each form does to A at the receiver, as build/bench/error_parts splits it:

  Omega part      Acap(Omega~(r), n . Upsilon) - Acap(Omega, n . Upsilon)
  direction part  Acap(Omega, n . Upsilon~(r)) - Acap(Omega, n . Upsilon)

with the exact Omega, Upsilon at the receiver. No angular resolution, filter or depth cube is
involved: what is left is the form's (and the fit's objective's), beside the mean A.

  build/bench/radial_lines MESH contact 300 > lines.txt
  /usr/bin/python3 bench/radial_forms.py lines.txt [--reach K,...] [--old-drift]

Omega forms (q = 1/Omega~ = a r^2 + b r + c + ...; the fit of kernels/aof_math.h, weights
s(Omega) = max(1 - Omega / 2 pi, 1 / pi)^2, q >= 1 / 2 pi): `three` (METHOD.md), `d/r` (format
versions 3 to 5), `near` (version 6's: d v + e v^2, v = 0.05 / (0.05 + r - r0)). Direction
forms (Upsilon~ = normalize(C(r) - r w), sum of squared angles): `single` (C0, METHOD.md),
`drift` (C0 + C1 g, g = 0.04 / (0.04 + r - r0) - 1, version 5's), `two drifts` (version 6's:
that plus C2 g' with a reach of 0.3, fitted from the single drift's optimum; over one line's
six samples alone it is ill-conditioned, which a stored texel's four fine lines are not); --reach adds the drift with
other reaches K (`k=K`), --old-drift format versions 3 and 4's 1 / (1 + r) - 1 / (1 + r0)."""
import argparse
import math

import numpy as np
from scipy.optimize import least_squares

TWO_PI = 2.0 * math.pi


def acap(Omega, cb):
    """kernels/aof_runtime.h's aofAcap."""
    h = min(max(Omega / TWO_PI, 0.0), 1.0)
    cb = min(max(cb, -1.0), 1.0)
    s2 = h * (2.0 - h)
    if not s2 > 0.0:
        return 0.0
    if cb * cb >= s2:
        return cb * s2 if cb > 0.0 else 0.0
    sb = math.sqrt(1.0 - cb * cb)
    x = (1.0 - h) / math.sqrt(s2)
    y = min(max(-x * cb / sb, -1.0), 1.0)
    q = sb * math.sqrt(1.0 - y * y)
    return min(max(((cb * math.acos(y) - x * q) * s2 + math.atan2(q, x)) / math.pi, 0.0), 1.0)


def omega_basis(form, r, r0):
    cols = [r * r, r, np.ones_like(r)]
    if form == "d/r":
        cols.append(1.0 / r)
    elif form == "near":
        v = 0.05 / (0.05 + np.maximum(r - r0, 0.0))
        cols += [v, v * v]
    return np.stack(cols, 1)


def fit_omega(form, r, Omega, r0):
    seen = Omega > 0.0
    r, Omega = r[seen], Omega[seen]
    phi = omega_basis(form, r, r0)
    s = np.maximum(1.0 - Omega / TWO_PI, 1.0 / math.pi) ** 2
    start = np.linalg.lstsq(phi * np.sqrt(s * Omega ** 4)[:, None], np.sqrt(s * Omega ** 4) / Omega, rcond=None)[0]

    def residual(theta):
        q = np.maximum(phi @ theta, 1.0 / TWO_PI)
        return np.sqrt(s) * (Omega - 1.0 / q)

    return least_squares(residual, start, method="lm").x


def drift_columns(form, r, r0):
    if form == "single":
        return []
    if form.startswith("k="):
        k = float(form[2:])
        return [k / (k + np.maximum(r - r0, 0.0)) - 1.0]
    if form == "old":
        return [1.0 / (1.0 + r) - 1.0 / (1.0 + r0)]
    columns = [0.04 / (0.04 + np.maximum(r - r0, 0.0)) - 1.0]
    if form == "two drifts":
        columns.append(0.3 / (0.3 + np.maximum(r - r0, 0.0)) - 1.0)
    return columns


def fit_direction(form, r, Omega, Upsilon, w, r0, parameters=False):
    seen = Omega > 0.0
    r, U = r[seen], Upsilon[seen]
    x = r[:, None] * w[None, :]
    g = drift_columns(form, r, r0)
    blocks = 1 + len(g)
    weights = [np.ones_like(r)] + g
    # Linear start: the centre whose model point is closest to every line x_i + t U_i, with a
    # ridge towards o (kernels/aof_math.h's aofFitDirectionModel).
    m = np.zeros((3 * blocks, 3 * blocks))
    rhs = np.zeros(3 * blocks)
    for i in range(len(r)):
        projector = np.eye(3) - np.outer(U[i], U[i])
        for a in range(blocks):
            rhs[3 * a:3 * a + 3] += weights[a][i] * projector @ x[i]
            for b in range(blocks):
                m[3 * a:3 * a + 3, 3 * b:3 * b + 3] += weights[a][i] * weights[b][i] * projector
    m += 1e-3 * np.trace(m[:3, :3]) / 3.0 * np.eye(3 * blocks)
    start = np.linalg.solve(m, rhs)
    if form == "two drifts":  # from the single drift's optimum (a joint linear start is poor)
        one = fit_direction("drift", r, Omega[seen], U, w, r0, parameters=True)
        start = np.concatenate([one, np.zeros(3)])

    def model(params, radii, points):
        centre = params[None, :3] + sum(params[None, 3 * (a + 1):3 * (a + 2)] * column[:, None]
                                        for a, column in enumerate(drift_columns(form, radii, r0)))
        towards = centre - points
        return towards / np.linalg.norm(towards, axis=1)[:, None]

    params = least_squares(lambda p: (model(p, r, x) - U).ravel(), start, method="lm").x
    if parameters:
        return params
    return lambda radius: model(params, np.array([radius]), radius * w[None, :])[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lines", help="bench/radial_lines output")
    parser.add_argument("--reach", default="", help="more drift reaches, comma-separated (bounding radii)")
    parser.add_argument("--old-drift", action="store_true", help="also format versions 3 and 4's drift")
    args = parser.parse_args()
    rows = [list(map(float, line.split())) for line in open(args.lines) if line.strip()]
    omega_forms = ["three", "d/r", "near"]
    direction_forms = ["single", "drift", "two drifts"] + ["k=" + k for k in args.reach.split(",") if k]
    if args.old_drift:
        direction_forms.append("old")
    omega_parts = {f: [] for f in omega_forms}
    direction_parts = {f: [] for f in direction_forms}
    mean_a = []
    for row in rows:
        r0 = row[0]
        n, w, A = np.array(row[2:5]), np.array(row[5:8]), row[8]
        samples = np.array(row[9:]).reshape(-1, 5)
        radii, Omega, Upsilon = samples[:-1, 0], samples[:-1, 1], samples[:-1, 2:5]
        at, exactOmega, exactUpsilon = samples[-1, 0], samples[-1, 1], samples[-1, 2:5]
        exact = acap(exactOmega, float(n @ exactUpsilon))
        mean_a.append(A)
        for form in omega_forms:
            theta = fit_omega(form, radii, Omega, r0)
            q = max(float(omega_basis(form, np.array([at]), r0) @ theta), 1.0 / TWO_PI)
            omega_parts[form].append(acap(1.0 / q, float(n @ exactUpsilon)) - exact)
        for form in direction_forms:
            direction = fit_direction(form, radii, Omega, Upsilon, w, r0)
            direction_parts[form].append(acap(exactOmega, float(n @ direction(at))) - exact)
    print("%s: %d receivers, mean A %.3f" % (args.lines, len(rows), np.mean(mean_a)))
    print("%-22s %9s %9s" % ("form", "MAE", "bias"))
    for title, parts in (("Omega", omega_parts), ("direction", direction_parts)):
        for form, values in parts.items():
            values = np.array(values)
            print("%-22s %9.4f %+9.4f" % ("%s: %s" % (title, form), np.abs(values).mean(), values.mean()))


if __name__ == "__main__":
    main()
