/* Pure functions shared by the OpenCL kernels and the C++ host: the cube-map convention,
 * exact texel solid angles, the cap integral Acap, the run-time field formula and the
 * per-texel fit. METHOD.md gives the formulas; names keep its symbols.
 *
 * Written once against `aof_real`, the includer's scalar type: float in the kernels,
 * float and double on the host (host/src/kernel_math.h includes this file once per type,
 * each inside its own namespace). Hence no include guard and no includes here.
 * The includer defines: aof_real, AOF_FN (function qualifiers), AOF_GLOBAL (address space of
 * sample arrays), AOF_R(x) (a literal of type aof_real), and provides aof_u32. */

/* 1/Omega stored for texels that never see the occluder (Omega = 1e-4 sr, A < 4e-5). */
#define AOF_Q_EMPTY AOF_R(1.0e4)
/* Levenberg-Marquardt iterations at most (each stops earlier once converged). */
#define AOF_FIT_ITERATIONS 30
/* C0 is the centre seen from the hull, a point near the occluder (bounding radius 1), and C1
 * its drift with distance (aofCentreDrift); bound both so that fp16 keeps them to 0.008 and
 * the direction's normalise cannot overflow (the drift reaches 15 on the bunny's texels). */
#define AOF_C0_MAX_RADIUS AOF_R(16.0)
#define AOF_C1_MAX_LENGTH AOF_R(16.0)
/* The Omega model's near terms d, e (aofModelOmega; dimensionless): fits stay far below (the
 * reader checks them, fp16 holds them). */
#define AOF_D_MAX AOF_R(64.0)
/* The most the five terms may cancel (aofQuadraticCancellation) before the fit keeps three,
 * a bound on fp16's error in Omega of 128 x 2^-11 = 6% at the worst texel's worst distance
 * (beetle's fits cancelled 2000-fold without it, and its fp16 field was off by 0.012 in A;
 * 0.004 with it, as with three terms; 32 and 64 cost accuracy on homer and fandisk). */
#define AOF_Q_CANCELLATION AOF_R(128.0)

/* ---- Cube-map convention: exactly OpenGL's (GL 4.6 core, section 8.13, Table 8.19) ---- */

/* Face index in GL order (+X, -X, +Y, -Y, +Z, -Z) and face coordinates u = sc/|ma|,
 * v = tc/|ma| in [-1, 1], where s = (u + 1)/2 and t = (v + 1)/2 are GL's texture coordinates.
 * Ties between axes go to x, then y (GL leaves them to the implementation). */
AOF_FN void aofFaceCoords(aof_real x, aof_real y, aof_real z, aof_u32* face, aof_real* u,
                          aof_real* v) {
  aof_real ax = fabs(x), ay = fabs(y), az = fabs(z);
  aof_real sc, tc, ma;
  if (ax >= ay && ax >= az) {
    ma = ax;
    tc = -y;
    if (x >= AOF_R(0.0)) { *face = 0u; sc = -z; } else { *face = 1u; sc = z; }
  } else if (ay >= az) {
    ma = ay;
    sc = x;
    if (y >= AOF_R(0.0)) { *face = 2u; tc = z; } else { *face = 3u; tc = -z; }
  } else {
    ma = az;
    tc = -y;
    if (z >= AOF_R(0.0)) { *face = 4u; sc = x; } else { *face = 5u; sc = -x; }
  }
  if (ma > AOF_R(0.0)) {
    *u = sc / ma;
    *v = tc / ma;
  } else {
    *u = AOF_R(0.0);
    *v = AOF_R(0.0);
  }
}

/* Inverse of aofFaceCoords: the (unnormalised, |major axis| = 1) direction of face coords. */
AOF_FN void aofFaceDirection(aof_u32 face, aof_real u, aof_real v, aof_real* x, aof_real* y,
                             aof_real* z) {
  switch (face) {
    case 0u: *x = AOF_R(1.0); *y = -v; *z = -u; break;
    case 1u: *x = AOF_R(-1.0); *y = -v; *z = u; break;
    case 2u: *x = u; *y = AOF_R(1.0); *z = v; break;
    case 3u: *x = u; *y = AOF_R(-1.0); *z = -v; break;
    case 4u: *x = u; *y = -v; *z = AOF_R(1.0); break;
    default: *x = -u; *y = -v; *z = AOF_R(-1.0); break;
  }
}

/* Face coordinate of the centre of texel column (or row) i on a face of `size` texels. */
AOF_FN aof_real aofTexelCentreCoord(aof_u32 i, aof_u32 size) {
  return (AOF_R(2.0) * (aof_real)i + AOF_R(1.0)) / (aof_real)size - AOF_R(1.0);
}

/* Texel index (face * size^2 + row * size + column; rows follow GL's t) for a direction. */
AOF_FN aof_u32 aofDirectionToTexel(aof_real x, aof_real y, aof_real z, aof_u32 size) {
  aof_u32 face;
  aof_real u, v;
  aofFaceCoords(x, y, z, &face, &u, &v);
  aof_real fs = (u + AOF_R(1.0)) * AOF_R(0.5) * (aof_real)size;
  aof_real ft = (v + AOF_R(1.0)) * AOF_R(0.5) * (aof_real)size;
  int column = (int)floor(fs), row = (int)floor(ft);
  column = column < 0 ? 0 : (column >= (int)size ? (int)size - 1 : column);
  row = row < 0 ? 0 : (row >= (int)size ? (int)size - 1 : row);
  return face * size * size + (aof_u32)row * size + (aof_u32)column;
}

/* Unit direction through the centre of a texel. */
AOF_FN void aofTexelDirection(aof_u32 texel, aof_u32 size, aof_real* x, aof_real* y,
                              aof_real* z) {
  aof_u32 face = texel / (size * size);
  aof_u32 inFace = texel - face * size * size;
  aof_real u = aofTexelCentreCoord(inFace % size, size);
  aof_real v = aofTexelCentreCoord(inFace / size, size);
  aofFaceDirection(face, u, v, x, y, z);
  aof_real inv = AOF_R(1.0) / sqrt(*x * *x + *y * *y + *z * *z);
  *x *= inv;
  *y *= inv;
  *z *= inv;
}

/* Solid angle of the face-plane rectangle [0, u] x [0, v] seen from the cube's centre. */
AOF_FN aof_real aofFaceAreaElement(aof_real u, aof_real v) {
  return atan2(u * v, sqrt(u * u + v * v + AOF_R(1.0)));
}

/* Exact solid angle of texel (column, row) on any face; the same on all six faces. */
AOF_FN aof_real aofTexelSolidAngle(aof_u32 column, aof_u32 row, aof_u32 size) {
  aof_real u0 = AOF_R(2.0) * (aof_real)column / (aof_real)size - AOF_R(1.0);
  aof_real u1 = AOF_R(2.0) * (aof_real)(column + 1u) / (aof_real)size - AOF_R(1.0);
  aof_real v0 = AOF_R(2.0) * (aof_real)row / (aof_real)size - AOF_R(1.0);
  aof_real v1 = AOF_R(2.0) * (aof_real)(row + 1u) / (aof_real)size - AOF_R(1.0);
  return aofFaceAreaElement(u1, v1) - aofFaceAreaElement(u0, v1) -
         aofFaceAreaElement(u1, v0) + aofFaceAreaElement(u0, v0);
}

#include "aof_runtime.h"

/* ---- The per-texel fit (METHOD.md, Precomputation step 4) ----
 * A stored texel is fitted to the samples of the fine texels around it, each weighted by a
 * Gaussian of its angular distance: a low-pass filter and the fit in one least-squares
 * problem (step 5). Samples: point i of fine texel f is at points[4 (f K + k) + 0..3] =
 * (x, y, z, r) and its coverage at coverage[4 (f K + k) + 0..3] = (Omega, integral of w). */

#define AOF_SAMPLE_ARGS                                                                    \
  AOF_GLOBAL const aof_u32 *fineIndex, AOF_GLOBAL const aof_real *fineWeight,              \
      aof_u32 neighbourCount, aof_u32 radialCount, AOF_GLOBAL const aof_real *points,      \
      AOF_GLOBAL const aof_real *coverage
#define AOF_SAMPLE_PASS fineIndex, fineWeight, neighbourCount, radialCount, points, coverage
#define AOF_FOR_EACH_SAMPLE(sampleOffset, weight)                                          \
  for (aof_u32 n_ = 0u; n_ < neighbourCount; ++n_)                                         \
    for (aof_u32 k_ = 0u, sampleOffset = 4u * (fineIndex[n_] * radialCount);               \
         k_ < radialCount; ++k_, sampleOffset += 4u)                                       \
      for (aof_real weight = fineWeight[n_], once_ = AOF_R(1.0); once_ > AOF_R(0.0);       \
           once_ = AOF_R(0.0))

/* Largest system the fits solve: the direction model's (C0, C1). */
#define AOF_MAX_UNKNOWNS 9

/* Solves the symmetric positive definite n x n system m x = rhs (m row-major, n at most
 * AOF_MAX_UNKNOWNS) by Cholesky. Returns 0 (x untouched) when m is not numerically
 * positive definite. */
AOF_FN int aofSolveSpd(const aof_real* m, const aof_real* rhs, aof_real* x, int n) {
  aof_real l[AOF_MAX_UNKNOWNS * AOF_MAX_UNKNOWNS];
  aof_real y[AOF_MAX_UNKNOWNS];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      aof_real sum = m[n * i + j];
      for (int k = 0; k < j; ++k) sum -= l[n * i + k] * l[n * j + k];
      if (i == j) {
        /* The first pivot only has to be positive; later ones must not have cancelled. */
        if (!(sum > (i == 0 ? AOF_R(0.0) : AOF_R(1.0e-12) * m[n * i + i]))) return 0;
        l[n * i + i] = sqrt(sum);
      } else {
        l[n * i + j] = sum / l[n * j + j];
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    aof_real sum = rhs[i];
    for (int k = 0; k < i; ++k) sum -= l[n * i + k] * y[k];
    y[i] = sum / l[n * i + i];
  }
  for (int i = n - 1; i >= 0; --i) {
    aof_real sum = y[i];
    for (int k = i + 1; k < n; ++k) sum -= l[n * k + i] * y[k];
    y[i] = sum / l[n * i + i];
    if (!(fabs(y[i]) < AOF_R(1.0e30))) return 0;
  }
  for (int i = 0; i < n; ++i) x[i] = y[i];
  return 1;
}

/* One Levenberg-Marquardt step: solves (JtJ + mu diag(JtJ) + floor I) step = rhs. */
AOF_FN int aofDampedStep(const aof_real* jtj, const aof_real* rhs, aof_real mu, aof_real floor, aof_real* step,
                         int n) {
  aof_real damped[AOF_MAX_UNKNOWNS * AOF_MAX_UNKNOWNS];
  for (int i = 0; i < n * n; ++i) damped[i] = jtj[i];
  for (int i = 0; i < n; ++i) damped[(n + 1) * i] += mu * jtj[(n + 1) * i] + floor;
  return aofSolveSpd(damped, rhs, step, n);
}

/* Adds one weighted residual's Gauss-Newton terms: jtj += w jac jac^T (its lower triangle,
 * all that aofSolveSpd reads), jtr += w jac r. */
AOF_FN void aofAccumulateNormal(aof_real* jtj, aof_real* jtr, const aof_real* jac, aof_real w, aof_real residual,
                                int n) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) jtj[n * i + j] += w * jac[i] * jac[j];
    jtr[i] += w * jac[i] * residual;
  }
}

/* Takes the candidate when it lowers the objective: returns 1 (improved), -1 (improved by
 * less than 1e-6 relative: converged) or 0 (rejected). */
AOF_FN int aofAcceptIfBetter(aof_real* params, const aof_real* candidate, int n, aof_real candidateObjective,
                             aof_real* objective) {
  if (!(candidateObjective < *objective)) return 0;
  for (int i = 0; i < n; ++i) params[i] = candidate[i];
  const int improved = *objective - candidateObjective > AOF_R(1.0e-6) * *objective ? 1 : -1;
  *objective = candidateObjective;
  return improved;
}

/* After a step (accepted: 1 improved, -1 converged, 0 rejected), adapts the damping mu.
 * Returns 0 when the iteration should stop. */
AOF_FN int aofAdaptDamping(int accepted, aof_real* mu) {
  if (accepted < 0) return 0;
  *mu = accepted ? *mu * AOF_R(0.3) : *mu * AOF_R(10.0);
  return *mu <= AOF_R(1.0e8);
}

/* The Omega fit works in t = r / rScale, with the near variable in it: v(t) =
 * kt / (kt + max(t - t0, 0)), t0 = r0 / rScale and kt = AOF_OMEGA_NEAR_SCALE / rScale, which is
 * aofOmegaNearTerm's v at r = t rScale (dimensionless: the stored d, e are the fit's). */
AOF_FN aof_real aofNearVariable(aof_real t, aof_real t0, aof_real kt) {
  return kt / (kt + (t > t0 ? t - t0 : AOF_R(0.0)));
}

/* q(t) = a t^2 + b t + c + d v + e v^2 with theta = (a, b, c, d, e), v = aofNearVariable. */
AOF_FN aof_real aofQuadratic(const aof_real* theta, aof_real t, aof_real t0, aof_real kt) {
  aof_real v = aofNearVariable(t, t0, kt);
  return (theta[0] * t + theta[1]) * t + theta[2] + (theta[3] + theta[4] * v) * v;
}

/* Brackets searched for q's stationary points between tMin and 1 (log-spaced). */
#define AOF_Q_BRACKETS 24

/* q'(t) = 2 a t + b - (d + 2 e v) v^2 / kt beyond t0 (v' = -v^2 / kt there, 0 before). */
AOF_FN aof_real aofQuadraticSlope(const aof_real* theta, aof_real t, aof_real t0, aof_real kt) {
  aof_real v = aofNearVariable(t, t0, kt);
  aof_real near = t > t0 ? (theta[3] + AOF_R(2.0) * theta[4] * v) * v * v / kt : AOF_R(0.0);
  return AOF_R(2.0) * theta[0] * t + theta[1] - near;
}

/* The smallest value of q on [tMin, 1], for finite theta: the ends and every stationary
 * point, where q'(t) changes sign from - to + (bisected within each of AOF_Q_BRACKETS
 * log-spaced brackets; with d = e = 0 the quadratic's vertex, exactly). */
AOF_FN aof_real aofQuadraticMin(const aof_real* theta, aof_real tMin, aof_real t0, aof_real kt) {
  aof_real low = fmin(aofQuadratic(theta, tMin, t0, kt), aofQuadratic(theta, AOF_R(1.0), t0, kt));
  if (theta[3] == AOF_R(0.0) && theta[4] == AOF_R(0.0)) {
    if (theta[0] > AOF_R(0.0)) {
      aof_real tVertex = -theta[1] / (AOF_R(2.0) * theta[0]);
      if (tVertex > tMin && tVertex < AOF_R(1.0)) low = fmin(low, aofQuadratic(theta, tVertex, t0, kt));
    }
    return low;
  }
  aof_real ratio = pow(AOF_R(1.0) / tMin, AOF_R(1.0) / (aof_real)AOF_Q_BRACKETS);
  aof_real t1 = tMin;
  aof_real g0 = aofQuadraticSlope(theta, t1, t0, kt);
  for (int k = 0; k < AOF_Q_BRACKETS; ++k) {
    aof_real tLow = t1;
    t1 = k + 1 == AOF_Q_BRACKETS ? AOF_R(1.0) : tLow * ratio;
    aof_real g1 = aofQuadraticSlope(theta, t1, t0, kt);
    if (g0 < AOF_R(0.0) && g1 >= AOF_R(0.0)) { /* q falls, then rises: a minimum inside */
      aof_real lo = tLow, hi = t1;
      for (int i = 0; i < 30; ++i) {
        aof_real mid = AOF_R(0.5) * (lo + hi);
        if (aofQuadraticSlope(theta, mid, t0, kt) < AOF_R(0.0)) lo = mid; else hi = mid;
      }
      low = fmin(low, aofQuadratic(theta, AOF_R(0.5) * (lo + hi), t0, kt));
    }
    g0 = g1;
  }
  return low;
}

/* The model is usable when q(t) >= 1/(2 pi) (Omega <= 2 pi) on all of [tMin, 1]; written
 * so that a NaN anywhere makes it unusable. */
AOF_FN int aofQuadraticValid(const aof_real* theta, aof_real tMin, aof_real t0, aof_real kt) {
  return aofQuadratic(theta, tMin, t0, kt) >= AOF_Q_FLOOR && aofQuadratic(theta, AOF_R(1.0), t0, kt) >= AOF_Q_FLOOR &&
         aofQuadraticMin(theta, tMin, t0, kt) >= AOF_Q_FLOOR;
}

/* The most a receiver's A can move per steradian of Omega, over all receiver normals
 * (squared, without the common factor 1/pi^2): (1 - Omega / 2 pi) for a receiver facing the
 * cap (A = 1 - (1 - Omega / 2 pi)^2), never below 1/pi (a cap near a hemisphere, half below a
 * tilted receiver's horizon). The Omega fit weighs each sample by it, so that the samples
 * near the surface, whose Omega is close to 2 pi but moves A little, do not bend the far
 * field (on a disc's axis the plain Omega fit gave A 0.257 for 0.200 two radii out). */
AOF_FN aof_real aofOmegaSensitivity(aof_real Omega) {
  aof_real slope = fmax(AOF_R(1.0) - Omega / AOF_TWO_PI, AOF_R(1.0) / AOF_PI);
  return slope * slope;
}

/* sum_i w_i s(Omega_i) (Omega_i - 1/q(t_i))^2 */
AOF_FN aof_real aofOmegaObjective(const aof_real* theta, aof_real rScale, aof_real t0, aof_real kt, AOF_SAMPLE_ARGS) {
  aof_real sum = AOF_R(0.0), inverseScale = AOF_R(1.0) / rScale;
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real residual = coverage[s] - AOF_R(1.0) / aofQuadratic(theta, points[s + 3u] * inverseScale, t0, kt);
    sum += w * aofOmegaSensitivity(coverage[s]) * residual * residual;
  }
  return sum;
}

/* aofRefineOmega's Gauss-Newton normal equations at theta (lower triangle of jtj): 1/q's
 * derivatives, with nearTerms the near terms' too, each column less its value at tPin; with
 * holdA none for a. */
AOF_FN void aofOmegaNormalEquations(const aof_real* theta, aof_real inverseScale, aof_real t0, aof_real kt,
                                    int nearTerms, int holdA, aof_real tPin, aof_real vPin, aof_real* jtj,
                                    aof_real* jtr, AOF_SAMPLE_ARGS) {
  for (int i = 0; i < 25; ++i) jtj[i] = AOF_R(0.0);
  for (int i = 0; i < 5; ++i) jtr[i] = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real t = points[s + 3u] * inverseScale;
    aof_real v = aofNearVariable(t, t0, kt);
    aof_real q = aofQuadratic(theta, t, t0, kt);
    aof_real inverse = AOF_R(1.0) / q;
    aof_real residual = coverage[s] - inverse;
    aof_real inv2 = inverse * inverse; /* d(1/q)/dtheta = -phi / q^2 */
    aof_real jac[5] = {holdA ? AOF_R(0.0) : -(t * t - tPin * tPin) * inv2, -(t - tPin) * inv2,
                       nearTerms ? AOF_R(0.0) : -inv2,
                       nearTerms ? -(v - vPin) * inv2 : AOF_R(0.0),
                       nearTerms ? -(v * v - vPin * vPin) * inv2 : AOF_R(0.0)};
    aofAccumulateNormal(jtj, jtr, jac, w * aofOmegaSensitivity(coverage[s]), residual, 5);
  }
}

/* Levenberg-Marquardt on sum w s(Omega) (Omega - 1/q)^2 from theta (valid, its objective in
 * *objective), keeping q >= 1/(2 pi) on [tMin, 1]. Three terms (d, e held at 0), or, with
 * nearTerms, all five, q(tMin) kept where theta has it, c following the others (its
 * Jacobian column 0, the rest's shifted by their value at tMin): the fit usually presses
 * against Omega(rMin) <= 2 pi there (the nearest samples see nearly a hemisphere), where every
 * free step would leave the valid set, and a switch on whether it does would make the field
 * jump with rounding. A step that leaves the valid set is halved back towards it. A rejected
 * step leaves theta, so the normal equations are kept and only the damping changes. holdA
 * keeps a as it is. */
AOF_FN void aofRefineOmega(aof_real rScale, aof_real tMin, aof_real t0, aof_real kt, int nearTerms, int holdA,
                           aof_real* theta, aof_real* objective, AOF_SAMPLE_ARGS) {
  aof_real inverseScale = AOF_R(1.0) / rScale;
  aof_real tPin = nearTerms ? tMin : AOF_R(0.0);
  aof_real vPin = aofNearVariable(tMin, t0, kt);
  aof_real qPin = aofQuadratic(theta, tMin, t0, kt);
  aof_real mu = AOF_R(1.0e-3);
  aof_real jtj[25];
  aof_real jtr[5];
  int stale = 1;
  for (int iteration = 0; iteration < AOF_FIT_ITERATIONS; ++iteration) {
    if (stale)
      aofOmegaNormalEquations(theta, inverseScale, t0, kt, nearTerms, holdA, tPin, vPin, jtj, jtr, AOF_SAMPLE_PASS);
    aof_real step[5];
    int accepted = 0;
    if (aofDampedStep(jtj, jtr, mu, AOF_R(1.0e-12), step, 5)) {
      aof_real candidate[5];
      for (int halving = 0; halving < 6; ++halving) {
        for (int i = 0; i < 5; ++i) candidate[i] = theta[i] + step[i];
        if (nearTerms)
          candidate[2] = qPin - ((candidate[0] * tMin + candidate[1]) * tMin + (candidate[3] + candidate[4] * vPin) * vPin);
        if (aofQuadraticValid(candidate, tMin, t0, kt)) {
          accepted = aofAcceptIfBetter(theta, candidate, 5,
                                       aofOmegaObjective(candidate, rScale, t0, kt, AOF_SAMPLE_PASS), objective);
          break;
        }
        for (int i = 0; i < 5; ++i) step[i] *= AOF_R(0.5);
      }
    }
    stale = accepted != 0;
    if (!aofAdaptDamping(accepted, &mu)) break;
  }
}

/* How far q's terms cancel on [tMin, 1]: the largest (|a| t^2 + |b| t + |c| + |d| v + |e| v^2) / q
 * at the ends, the middle (in log t) and just beyond the hull, where the near terms are
 * largest. fp16 stores each term to 2^-11 of itself, so q, and Omega, to this many times that. */
AOF_FN aof_real aofQuadraticCancellation(const aof_real* theta, aof_real tMin, aof_real t0, aof_real kt) {
  aof_real worst = AOF_R(1.0);
  for (int k = 0; k < 4; ++k) {
    aof_real t = k == 0 ? tMin : (k == 1 ? sqrt(tMin) : (k == 2 ? AOF_R(1.0) : fmax(tMin, t0 + kt)));
    aof_real v = aofNearVariable(t, t0, kt);
    aof_real terms = (fabs(theta[0]) * t + fabs(theta[1])) * t + fabs(theta[2]) + (fabs(theta[3]) + fabs(theta[4]) * v) * v;
    aof_real q = aofQuadratic(theta, t, t0, kt);
    worst = fmax(worst, q > AOF_R(0.0) ? terms / q : AOF_R(1.0e30));
  }
  return worst;
}

/* Whether the near terms can be stored: |d|, |e| within AOF_D_MAX and q's terms cancelling no
 * more than AOF_Q_CANCELLATION-fold (which fp16 cannot hold). */
AOF_FN int aofNearTermsStorable(const aof_real* theta, aof_real tMin, aof_real t0, aof_real kt) {
  return fabs(theta[3]) <= AOF_D_MAX && fabs(theta[4]) <= AOF_D_MAX &&
         aofQuadraticCancellation(theta, tMin, t0, kt) <= AOF_Q_CANCELLATION;
}

/* x rounded to 11 significant bits, as fp16 stores a normal number (ties to even). */
AOF_FN aof_real aofHalfPrecision(aof_real x) {
  int exponent;
  aof_real mantissa = frexp(x, &exponent);
  return ldexp(rint(mantissa * AOF_R(2048.0)) / AOF_R(2048.0), exponent);
}

/* Fits theta = (a, b, c, d, e) in t = r / rScale. Linear start of (a, b, c) on 1/Omega (weights
 * Omega^4 turn its residuals into Omega residuals to first order), then Levenberg-Marquardt
 * on sum w (Omega - 1/q)^2, keeping q >= 1/(2 pi) on [tMin, 1] (aofRefineOmega): first with
 * d = e = 0 (METHOD.md's 1 / (a r^2 + b r + c)), then, with extendedModel, with d and e free
 * from there, so that the five terms start from the three's optimum (a linear start with them
 * lands in poor minima; a pass with d alone between the two changed no error measured).
 * t0 = r0 / rScale, kt = AOF_OMEGA_NEAR_SCALE / rScale.
 * Returns AOF_FIT_* flags. */
AOF_FN aof_u32 aofFitOmega(aof_real rScale, aof_real tMin, aof_real t0, aof_real kt, int extendedModel, aof_real* theta,
                           aof_real* rms, AOF_SAMPLE_ARGS) {
  aof_real inverseScale = AOF_R(1.0) / rScale;
  aof_real m[9];
  aof_real rhs[3] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
  for (int i = 0; i < 9; ++i) m[i] = AOF_R(0.0);
  aof_real weightSum = AOF_R(0.0), seenWeight = AOF_R(0.0), omegaSum = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real Omega = coverage[s];
    weightSum += w;
    if (Omega > AOF_R(0.0)) {
      aof_real t = points[s + 3u] * inverseScale;
      aof_real phi[3] = {t * t, t, AOF_R(1.0)};
      aof_real o2 = Omega * Omega;
      aof_real wl = w * aofOmegaSensitivity(Omega) * o2 * o2;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m[3 * i + j] += wl * phi[i] * phi[j];
        rhs[i] += wl * phi[i] / Omega;
      }
      seenWeight += w;
      omegaSum += w * Omega;
    }
  }
  for (int i = 0; i < 5; ++i) theta[i] = AOF_R(0.0);
  theta[2] = AOF_Q_EMPTY;
  *rms = AOF_R(0.0);
  if (!(seenWeight > AOF_R(0.0))) {
    return AOF_FIT_EMPTY;
  }
  aof_u32 flags = 0u;
  /* Ridge: keeps the normal equations solvable when the radii are nearly equal. */
  aof_real ridge = AOF_R(1.0e-7) * (m[0] + m[4] + m[8]);
  for (int i = 0; i < 3; ++i) m[4 * i] += ridge;
  if (aofSolveSpd(m, rhs, theta, 3) && !aofQuadraticValid(theta, tMin, t0, kt)) {
    /* The linear fit dips below 1/(2 pi) somewhere (typically at the nearest samples, whose
     * Omega is close to 2 pi): lift it just enough to be valid, keeping its shape. */
    theta[2] += (AOF_Q_FLOOR - aofQuadraticMin(theta, tMin, t0, kt)) * AOF_R(1.0001) + AOF_R(1.0e-6);
  }
  if (!aofQuadraticValid(theta, tMin, t0, kt)) {
    /* Monotone fallback q = c, valid by construction: 1/q is the weighted mean Omega. */
    flags |= AOF_FIT_OMEGA_FALLBACK;
    aof_real meanOmega = omegaSum / weightSum;
    theta[0] = AOF_R(0.0);
    theta[1] = AOF_R(0.0);
    theta[2] = meanOmega > AOF_R(1.0) / AOF_Q_EMPTY ? AOF_R(1.0) / meanOmega : AOF_Q_EMPTY;
    if (theta[2] < AOF_Q_FLOOR) theta[2] = AOF_Q_FLOOR;
  }
  aof_real objective = aofOmegaObjective(theta, rScale, t0, kt, AOF_SAMPLE_PASS);
  aofRefineOmega(rScale, tMin, t0, kt, 0, 0, theta, &objective, AOF_SAMPLE_PASS);
  /* The near terms are kept unless d or e is beyond AOF_D_MAX or the terms cancel beyond
   * AOF_Q_CANCELLATION (which fp16 cannot hold). */
  if (extendedModel) {
    aof_real threeTerms[5] = {theta[0], theta[1], theta[2], theta[3], theta[4]};
    aof_real threeTermObjective = objective;
    aofRefineOmega(rScale, tMin, t0, kt, 1, 0, theta, &objective, AOF_SAMPLE_PASS);
    if (!aofNearTermsStorable(theta, tMin, t0, kt)) {
      for (int i = 0; i < 5; ++i) theta[i] = threeTerms[i];
      objective = threeTermObjective;
    }
  }
  /* fp16 files hold a to 11 significant bits, and a r^2 is the term whose rounding moves
   * Omega most: rounded alone, it made the sphere's fp16 field measurably rougher (the others'
   * rounding did not; docs/BAKE.md, "Payload"). So a is rounded to what fp16 holds and the
   * other terms are refitted around it, q(rMin) kept; where that would leave the valid set or
   * what fp16 can hold, a stays as fitted. */
  if (theta[0] != AOF_R(0.0)) {
    aof_real rounded[5] = {theta[0], theta[1], theta[2], theta[3], theta[4]};
    rounded[0] = aofHalfPrecision(theta[0] / (rScale * rScale)) * (rScale * rScale);
    rounded[2] -= (rounded[0] - theta[0]) * tMin * tMin;
    int nearTerms = rounded[3] != AOF_R(0.0) || rounded[4] != AOF_R(0.0);
    if (aofQuadraticValid(rounded, tMin, t0, kt)) {
      aof_real roundedObjective = aofOmegaObjective(rounded, rScale, t0, kt, AOF_SAMPLE_PASS);
      aofRefineOmega(rScale, tMin, t0, kt, nearTerms, 1, rounded, &roundedObjective, AOF_SAMPLE_PASS);
      if (!nearTerms || aofNearTermsStorable(rounded, tMin, t0, kt)) {
        for (int i = 0; i < 5; ++i) theta[i] = rounded[i];
        objective = roundedObjective;
      }
    }
  }
  *rms = sqrt(objective / weightSum);
  return flags;
}

/* The direction model's weights on its centres at distance r: 1 for C0, g(r) for C1
 * (aofCentreDrift, the near reach) and, with three blocks, g'(r) for C2 (the far reach). */
AOF_FN void aofDriftWeights(aof_real r, aof_real r0, int blocks, aof_real* g) {
  g[0] = AOF_R(1.0);
  g[1] = blocks > 1 ? aofCentreDrift(r, r0, AOF_R(AOF_CENTRE_DRIFT_SCALE)) : AOF_R(0.0);
  g[2] = blocks > 2 ? aofCentreDrift(r, r0, AOF_R(AOF_CENTRE_DRIFT_FAR_SCALE)) : AOF_R(0.0);
}

/* The direction model's centre at sample point x (points[s..s+3]) less x: C0 + C1 g + C2 g' - x,
 * the vector Upsilon~ normalises; g the point's aofDriftWeights. */
AOF_FN void aofModelCentreOffset(const aof_real* direction, const aof_real* g, AOF_GLOBAL const aof_real* points,
                                 aof_u32 s, aof_real* d) {
  for (int i = 0; i < 3; ++i)
    d[i] = direction[i] + g[1] * direction[3 + i] + g[2] * direction[6 + i] - points[s + (aof_u32)i];
}

/* sum_i w_i |Upsilon_i - Upsilon~(x_i)|^2 = 2 sum_i w_i (1 - Upsilon_i . Upsilon~(x_i)) over
 * samples that see the occluder (the squared angle to second order: a direction error moves
 * A linearly; METHOD.md's (1 - cos)^2, quartic in it, left Gauss-Newton far from its optimum), with
 * Upsilon~(x) = normalize(C0 + C1 g(|x|) + C2 g'(|x|) - x) (aofDriftWeights);
 * direction = (C0, C1, C2), blocks of them used. */
AOF_FN aof_real aofDirectionObjective(const aof_real* direction, int blocks, aof_real r0, AOF_SAMPLE_ARGS) {
  aof_real sum = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real ux = coverage[s + 1u], uy = coverage[s + 2u], uz = coverage[s + 3u];
    aof_real ulen = sqrt(ux * ux + uy * uy + uz * uz);
    if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0)) {
      aof_real g[3];
      aofDriftWeights(points[s + 3u], r0, blocks, g);
      aof_real d[3];
      aofModelCentreOffset(direction, g, points, s, d);
      aof_real dlen = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      aof_real cosine = dlen > AOF_R(0.0) ? (ux * d[0] + uy * d[1] + uz * d[2]) / (ulen * dlen) : AOF_R(0.0);
      sum += w * AOF_R(2.0) * (AOF_R(1.0) - cosine); /* |Upsilon~ - Upsilon|^2 */
    }
  }
  return sum;
}

/* The length of the 3-vector at v. */
AOF_FN aof_real aofLength3(const aof_real* v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Scales the 3-vector at v down to length at most `limit`; returns 1 when it had to. */
AOF_FN int aofClampLength(aof_real* v, aof_real limit) {
  aof_real len = aofLength3(v);
  if (len <= limit) return 0;
  aof_real shrink = len < AOF_R(1.0e30) ? limit / len : AOF_R(0.0);
  for (int i = 0; i < 3; ++i) v[i] = shrink > AOF_R(0.0) ? v[i] * shrink : AOF_R(0.0); /* NaN, inf: to 0 */
  return 1;
}

/* aofRefineDirection's Gauss-Newton normal equations at `direction` (lower triangle of jtj,
 * n = 3 blocks unknowns). */
AOF_FN void aofDirectionNormalEquations(const aof_real* direction, int blocks, aof_real r0, aof_real* jtj, aof_real* jtr,
                                        AOF_SAMPLE_ARGS) {
  int n = 3 * blocks;
  for (int i = 0; i < 81; ++i) jtj[i] = AOF_R(0.0);
  for (int i = 0; i < 9; ++i) jtr[i] = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real u[3] = {coverage[s + 1u], coverage[s + 2u], coverage[s + 3u]};
    aof_real ulen = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    aof_real g[3];
    aofDriftWeights(points[s + 3u], r0, blocks, g);
    aof_real d[3];
    aofModelCentreOffset(direction, g, points, s, d);
    aof_real dlen = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0) && dlen > AOF_R(1.0e-6)) {
      for (int i = 0; i < 3; ++i) {
        u[i] /= ulen;
        d[i] /= dlen;
      }
      /* Residual vector Upsilon_i - d, d = normalize(C0 + g C1 + g' C2 - x): d(d)/dC0 =
       * P / |C0 + g C1 + g' C2 - x| with the projector P = I - d d^T, g and g' times that for
       * C1 and C2. P is symmetric and idempotent, so the Gauss-Newton terms are
       * w g_a g_b P / |..|^2 (block a, b) and w g_a P (Upsilon_i - d) / |..|: the lower
       * triangle, which is all aofSolveSpd reads. */
      aof_real residual[3] = {u[0] - d[0], u[1] - d[1], u[2] - d[2]};
      aof_real along = d[0] * residual[0] + d[1] * residual[1] + d[2] * residual[2];
      aof_real inverseLength = AOF_R(1.0) / dlen;
      for (int a = 0; a < blocks; ++a) {
        aof_real ga = w * g[a] * inverseLength;
        for (int i = 0; i < 3; ++i) {
          jtr[3 * a + i] += ga * (residual[i] - d[i] * along);
          for (int b = 0; b <= a; ++b) {
            aof_real gab = ga * g[b] * inverseLength;
            for (int j = 0; j < 3; ++j)
              jtj[n * (3 * a + i) + 3 * b + j] += gab * ((i == j ? AOF_R(1.0) : AOF_R(0.0)) - d[i] * d[j]);
          }
        }
      }
    }
  }
}

/* Levenberg-Marquardt on the angular objective over the first `blocks` centres, from
 * direction (the rest held at 0); as in aofRefineOmega, a rejected step keeps the normal
 * equations. */
AOF_FN void aofRefineDirection(aof_real* direction, int blocks, aof_real r0, AOF_SAMPLE_ARGS) {
  int n = 3 * blocks;
  aof_real objective = aofDirectionObjective(direction, blocks, r0, AOF_SAMPLE_PASS);
  aof_real mu = AOF_R(1.0e-3);
  aof_real jtj[81];
  aof_real jtr[9];
  int stale = 1;
  for (int iteration = 0; iteration < AOF_FIT_ITERATIONS; ++iteration) {
    if (stale) aofDirectionNormalEquations(direction, blocks, r0, jtj, jtr, AOF_SAMPLE_PASS);
    aof_real scale = (jtj[0] + jtj[n + 1] + jtj[2 * n + 2]) / AOF_R(3.0) + AOF_R(1.0e-20);
    aof_real step[9];
    int accepted = 0;
    if (aofDampedStep(jtj, jtr, mu, AOF_R(1.0e-9) * scale, step, n)) {
      aof_real candidate[9];
      for (int i = 0; i < 9; ++i) candidate[i] = i < n ? direction[i] + step[i] : direction[i];
      accepted = aofAcceptIfBetter(direction, candidate, n, aofDirectionObjective(candidate, blocks, r0, AOF_SAMPLE_PASS),
                                   &objective);
    }
    stale = accepted != 0;
    if (!aofAdaptDamping(accepted, &mu)) break;
  }
}

/* Fits the direction model (C0, C1, C2): a linear start of (C0, C1) where each sample's model
 * centre C0 + g_i C1 is closest to its line x_i + s Upsilon_i, with a small ridge towards o
 * and C1 = 0 for the rank-deficient cases (all lines parallel, all samples at one distance),
 * then Levenberg-Marquardt on the angular objective with `blocks` centres (a joint linear start
 * of three lands in poor minima: C2 starts at 0 from the two's optimum). With one block, C1 and
 * C2 stay 0 (METHOD.md's model: g = 0 decouples C1, which the ridge holds at 0). */
AOF_FN void aofFitDirectionModel(aof_real* direction, int blocks, aof_real r0, AOF_SAMPLE_ARGS) {
  aof_real m[36];
  aof_real rhs[6];
  for (int i = 0; i < 36; ++i) m[i] = AOF_R(0.0);
  for (int i = 0; i < 6; ++i) rhs[i] = AOF_R(0.0);
  aof_real seenWeight = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real u[3] = {coverage[s + 1u], coverage[s + 2u], coverage[s + 3u]};
    aof_real ulen = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0)) {
      for (int i = 0; i < 3; ++i) u[i] /= ulen;
      aof_real g = blocks > 1 ? aofCentreDrift(points[s + 3u], r0, AOF_R(AOF_CENTRE_DRIFT_SCALE)) : AOF_R(0.0);
      aof_real px[3] = {points[s], points[s + 1u], points[s + 2u]};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          aof_real projector = w * ((i == j ? AOF_R(1.0) : AOF_R(0.0)) - u[i] * u[j]);
          m[6 * i + j] += projector;
          m[6 * i + j + 3] += g * projector;
          m[6 * (i + 3) + j] += g * projector;
          m[6 * (i + 3) + j + 3] += g * g * projector;
          rhs[i] += projector * px[j];
          rhs[i + 3] += g * projector * px[j];
        }
      }
      seenWeight += w;
    }
  }
  for (int i = 0; i < 9; ++i) direction[i] = AOF_R(0.0);
  if (!(seenWeight > AOF_R(0.0))) {
    return;
  }
  /* One ridge for both: g <= 1, so C1's block is never larger than C0's. */
  aof_real ridge = AOF_R(1.0e-3) * (m[0] + m[7] + m[14]) / AOF_R(3.0);
  for (int i = 0; i < 6; ++i) m[7 * i] += ridge;
  if (!aofSolveSpd(m, rhs, direction, 6)) {
    for (int i = 0; i < 6; ++i) direction[i] = AOF_R(0.0);
  }
  aofRefineDirection(direction, blocks > 1 ? 2 : 1, r0, AOF_SAMPLE_PASS);
  if (blocks > 2) aofRefineDirection(direction, 3, r0, AOF_SAMPLE_PASS);
}

/* Fits the direction model, falling back to fewer centres where one leaves its bound: there
 * they nearly cancel (C0 far out, C1 pulling it back), which fp16 cannot store and bounding each
 * alone would break. Returns AOF_FIT_DIRECTION_CLAMPED when the single centre still had to be
 * bounded. direction: 9 values (C0, C1, C2). */
AOF_FN aof_u32 aofFitDirection(aof_real* direction, int extendedModel, aof_real r0, AOF_SAMPLE_ARGS) {
  int blocks = extendedModel > 1 ? 3 : (extendedModel ? 2 : 1);
  aofFitDirectionModel(direction, blocks, r0, AOF_SAMPLE_PASS);
  while (blocks > 1 && !(aofLength3(direction) <= AOF_C0_MAX_RADIUS && aofLength3(direction + 3) <= AOF_C1_MAX_LENGTH &&
                         aofLength3(direction + 6) <= AOF_C1_MAX_LENGTH)) {
    blocks -= 1;
    aofFitDirectionModel(direction, blocks, r0, AOF_SAMPLE_PASS);
  }
  int clamped = aofClampLength(direction, AOF_C0_MAX_RADIUS);
  clamped |= aofClampLength(direction + 3, AOF_C1_MAX_LENGTH);
  clamped |= aofClampLength(direction + 6, AOF_C1_MAX_LENGTH);
  return clamped ? AOF_FIT_DIRECTION_CLAMPED : 0u;
}

/* Fits one stored texel: model = (a, b, c, C0x, C0y, C0z, C1x, C1y, C1z, d, e, C2x, C2y, C2z)
 * with a, b, c for r in bounding radii and d, e the near terms' (aofModelOmega with the near
 * scale AOF_OMEGA_NEAR_SCALE), valid for r in [rMin, rMax]. extendedModel 0 (a sheet's field):
 * METHOD.md's model, C1 = C2 = 0 and d = e = 0; 1: C2 = 0 (one fine texel per stored texel:
 * FitProblem::secondDrift); 2: all of it. */
AOF_FN aof_u32 aofFitTexel(aof_real rMin, aof_real rMax, aof_real r0, int extendedModel, aof_real* model, aof_real* omegaRms,
                           AOF_SAMPLE_ARGS) {
  aof_real theta[5];
  aof_real tMin = rMin / rMax;
  aof_u32 flags = aofFitOmega(rMax, tMin, r0 / rMax, AOF_R(AOF_OMEGA_NEAR_SCALE) / rMax, extendedModel, theta, omegaRms,
                              AOF_SAMPLE_PASS);
  model[0] = theta[0] / (rMax * rMax);
  model[1] = theta[1] / rMax;
  model[2] = theta[2];
  model[9] = theta[3];
  model[10] = theta[4];
  aof_real direction[9];
  flags |= aofFitDirection(direction, extendedModel, r0, AOF_SAMPLE_PASS);
  for (int i = 0; i < 6; ++i) model[3 + i] = direction[i];
  for (int i = 0; i < 3; ++i) model[11 + i] = direction[6 + i];
  return flags;
}
