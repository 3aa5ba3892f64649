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
/* C0 is a point near the occluder (bounding radius 1); bound it so fp16 stays safe. */
#define AOF_C0_MAX_RADIUS AOF_R(4.0)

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

/* Solves the symmetric positive definite 3x3 system m x = rhs (m row-major) by Cholesky.
 * Returns 0 (x untouched) when m is not numerically positive definite. */
AOF_FN int aofSolveSpd3(const aof_real* m, const aof_real* rhs, aof_real* x) {
  aof_real d0 = m[0];
  if (!(d0 > AOF_R(0.0))) return 0;
  aof_real l00 = sqrt(d0);
  aof_real l10 = m[3] / l00, l20 = m[6] / l00;
  aof_real d1 = m[4] - l10 * l10;
  if (!(d1 > AOF_R(1.0e-12) * m[4])) return 0;
  aof_real l11 = sqrt(d1);
  aof_real l21 = (m[7] - l20 * l10) / l11;
  aof_real d2 = m[8] - l20 * l20 - l21 * l21;
  if (!(d2 > AOF_R(1.0e-12) * m[8])) return 0;
  aof_real l22 = sqrt(d2);
  aof_real y0 = rhs[0] / l00;
  aof_real y1 = (rhs[1] - l10 * y0) / l11;
  aof_real y2 = (rhs[2] - l20 * y0 - l21 * y1) / l22;
  aof_real x2 = y2 / l22;
  aof_real x1 = (y1 - l21 * x2) / l11;
  aof_real x0 = (y0 - l10 * x1 - l20 * x2) / l00;
  if (!(fabs(x0) < AOF_R(1.0e30) && fabs(x1) < AOF_R(1.0e30) && fabs(x2) < AOF_R(1.0e30)))
    return 0;
  x[0] = x0;
  x[1] = x1;
  x[2] = x2;
  return 1;
}

/* One Levenberg-Marquardt step: solves (JtJ + mu diag(JtJ) + floor I) step = rhs. */
AOF_FN int aofDampedStep(const aof_real* jtj, const aof_real* rhs, aof_real mu, aof_real floor, aof_real* step) {
  aof_real damped[9];
  for (int i = 0; i < 9; ++i) damped[i] = jtj[i];
  for (int i = 0; i < 3; ++i) damped[4 * i] += mu * jtj[4 * i] + floor;
  return aofSolveSpd3(damped, rhs, step);
}

/* Adds one weighted residual's Gauss-Newton terms: jtj += w jac jac^T, jtr += w jac r. */
AOF_FN void aofAccumulateNormal(aof_real* jtj, aof_real* jtr, const aof_real* jac, aof_real w, aof_real residual) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) jtj[3 * i + j] += w * jac[i] * jac[j];
    jtr[i] += w * jac[i] * residual;
  }
}

/* Takes the candidate when it lowers the objective: returns 1 (improved), -1 (improved by
 * less than 1e-7 relative: converged) or 0 (rejected). */
AOF_FN int aofAcceptIfBetter(aof_real* params, const aof_real* candidate, aof_real candidateObjective,
                             aof_real* objective) {
  if (!(candidateObjective < *objective)) return 0;
  for (int i = 0; i < 3; ++i) params[i] = candidate[i];
  const int improved = *objective - candidateObjective > AOF_R(1.0e-7) * *objective ? 1 : -1;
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

/* q(t) = a t^2 + b t + c with theta = (a, b, c); t is r / rMax. */
AOF_FN aof_real aofQuadratic(const aof_real* theta, aof_real t) {
  return (theta[0] * t + theta[1]) * t + theta[2];
}

/* The smallest value of q on [tMin, 1], for finite theta. */
AOF_FN aof_real aofQuadraticMin(const aof_real* theta, aof_real tMin) {
  aof_real low = fmin(aofQuadratic(theta, tMin), aofQuadratic(theta, AOF_R(1.0)));
  if (theta[0] > AOF_R(0.0)) {
    aof_real tVertex = -theta[1] / (AOF_R(2.0) * theta[0]);
    if (tVertex > tMin && tVertex < AOF_R(1.0)) low = fmin(low, aofQuadratic(theta, tVertex));
  }
  return low;
}

/* The model is usable when q(t) >= 1/(2 pi) (Omega <= 2 pi) on all of [tMin, 1]; written
 * so that a NaN anywhere makes it unusable. */
AOF_FN int aofQuadraticValid(const aof_real* theta, aof_real tMin) {
  return aofQuadratic(theta, tMin) >= AOF_Q_FLOOR && aofQuadratic(theta, AOF_R(1.0)) >= AOF_Q_FLOOR &&
         aofQuadraticMin(theta, tMin) >= AOF_Q_FLOOR;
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
AOF_FN aof_real aofOmegaObjective(const aof_real* theta, aof_real rScale, AOF_SAMPLE_ARGS) {
  aof_real sum = AOF_R(0.0), inverseScale = AOF_R(1.0) / rScale;
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real residual = coverage[s] - AOF_R(1.0) / aofQuadratic(theta, points[s + 3u] * inverseScale);
    sum += w * aofOmegaSensitivity(coverage[s]) * residual * residual;
  }
  return sum;
}

/* Fits theta = (a, b, c) in t = r / rScale. Linear start on 1/Omega (weights Omega^4 turn
 * its residuals into Omega residuals to first order), then Levenberg-Marquardt on
 * sum w (Omega - 1/q)^2, keeping q >= 1/(2 pi) on [tMin, 1]. Returns AOF_FIT_* flags. */
AOF_FN aof_u32 aofFitOmega(aof_real rScale, aof_real tMin, aof_real* theta, aof_real* rms,
                           AOF_SAMPLE_ARGS) {
  aof_real inverseScale = AOF_R(1.0) / rScale;
  aof_real m[9] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0),
                   AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
  aof_real rhs[3] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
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
  theta[0] = AOF_R(0.0);
  theta[1] = AOF_R(0.0);
  theta[2] = AOF_Q_EMPTY;
  *rms = AOF_R(0.0);
  if (!(seenWeight > AOF_R(0.0))) {
    return AOF_FIT_EMPTY;
  }
  aof_u32 flags = 0u;
  /* Ridge: keeps the normal equations solvable when the radii are nearly equal. */
  aof_real ridge = AOF_R(1.0e-7) * (m[0] + m[4] + m[8]);
  m[0] += ridge;
  m[4] += ridge;
  m[8] += ridge;
  if (aofSolveSpd3(m, rhs, theta) && !aofQuadraticValid(theta, tMin)) {
    /* The linear fit dips below 1/(2 pi) somewhere (typically at the nearest samples, whose
     * Omega is close to 2 pi): lift it just enough to be valid, keeping its shape. */
    theta[2] += (AOF_Q_FLOOR - aofQuadraticMin(theta, tMin)) * AOF_R(1.0001) + AOF_R(1.0e-6);
  }
  if (!aofQuadraticValid(theta, tMin)) {
    /* Monotone fallback q = c, valid by construction: 1/q is the weighted mean Omega. */
    flags |= AOF_FIT_OMEGA_FALLBACK;
    aof_real meanOmega = omegaSum / weightSum;
    theta[0] = AOF_R(0.0);
    theta[1] = AOF_R(0.0);
    theta[2] = meanOmega > AOF_R(1.0) / AOF_Q_EMPTY ? AOF_R(1.0) / meanOmega : AOF_Q_EMPTY;
    if (theta[2] < AOF_Q_FLOOR) theta[2] = AOF_Q_FLOOR;
  }
  aof_real objective = aofOmegaObjective(theta, rScale, AOF_SAMPLE_PASS);
  aof_real mu = AOF_R(1.0e-3);
  for (int iteration = 0; iteration < AOF_FIT_ITERATIONS; ++iteration) {
    aof_real jtj[9] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0),
                       AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
    aof_real jtr[3] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
    AOF_FOR_EACH_SAMPLE(s, w) {
      aof_real t = points[s + 3u] * inverseScale;
      aof_real q = aofQuadratic(theta, t);
      aof_real inverse = AOF_R(1.0) / q;
      aof_real residual = coverage[s] - inverse;
      aof_real inv2 = inverse * inverse; /* d(1/q)/dtheta = -phi / q^2 */
      aof_real jac[3] = {-t * t * inv2, -t * inv2, -inv2};
      aofAccumulateNormal(jtj, jtr, jac, w * aofOmegaSensitivity(coverage[s]), residual);
    }
    aof_real step[3];
    int accepted = 0;
    if (aofDampedStep(jtj, jtr, mu, AOF_R(1.0e-12), step)) {
      aof_real candidate[3] = {theta[0] + step[0], theta[1] + step[1], theta[2] + step[2]};
      if (aofQuadraticValid(candidate, tMin))
        accepted = aofAcceptIfBetter(theta, candidate, aofOmegaObjective(candidate, rScale, AOF_SAMPLE_PASS), &objective);
    }
    if (!aofAdaptDamping(accepted, &mu)) break;
  }
  *rms = sqrt(objective / weightSum);
  return flags;
}

/* sum_i w_i (1 - Upsilon_i . normalize(C0 - x_i))^2 over samples that see the occluder. */
AOF_FN aof_real aofC0Objective(const aof_real* C0, AOF_SAMPLE_ARGS) {
  aof_real sum = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real ux = coverage[s + 1u], uy = coverage[s + 2u], uz = coverage[s + 3u];
    aof_real ulen = sqrt(ux * ux + uy * uy + uz * uz);
    if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0)) {
      aof_real dx = C0[0] - points[s], dy = C0[1] - points[s + 1u], dz = C0[2] - points[s + 2u];
      aof_real dlen = sqrt(dx * dx + dy * dy + dz * dz);
      aof_real cosine = dlen > AOF_R(0.0) ? (ux * dx + uy * dy + uz * dz) / (ulen * dlen)
                                          : AOF_R(0.0);
      aof_real residual = AOF_R(1.0) - cosine;
      sum += w * residual * residual;
    }
  }
  return sum;
}

/* Fits C0: linear start at the point closest to the lines x_i + s Upsilon_i, with a ridge
 * towards o (the centre) for the rank-deficient all-parallel case, then Levenberg-Marquardt
 * on the angular objective. Returns AOF_FIT_C0_CLAMPED when C0 had to be bounded. */
AOF_FN aof_u32 aofFitC0(aof_real* C0, AOF_SAMPLE_ARGS) {
  aof_real m[9] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0),
                   AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
  aof_real rhs[3] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
  aof_real seenWeight = AOF_R(0.0);
  AOF_FOR_EACH_SAMPLE(s, w) {
    aof_real u[3] = {coverage[s + 1u], coverage[s + 2u], coverage[s + 3u]};
    aof_real ulen = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0)) {
      for (int i = 0; i < 3; ++i) u[i] /= ulen;
      aof_real px[3] = {points[s], points[s + 1u], points[s + 2u]};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          aof_real projector = (i == j ? AOF_R(1.0) : AOF_R(0.0)) - u[i] * u[j];
          m[3 * i + j] += w * projector;
          rhs[i] += w * projector * px[j];
        }
      }
      seenWeight += w;
    }
  }
  C0[0] = AOF_R(0.0);
  C0[1] = AOF_R(0.0);
  C0[2] = AOF_R(0.0);
  if (!(seenWeight > AOF_R(0.0))) {
    return 0u;
  }
  aof_real ridge = AOF_R(1.0e-3) * (m[0] + m[4] + m[8]) / AOF_R(3.0);
  m[0] += ridge;
  m[4] += ridge;
  m[8] += ridge;
  if (!aofSolveSpd3(m, rhs, C0)) {
    C0[0] = AOF_R(0.0);
    C0[1] = AOF_R(0.0);
    C0[2] = AOF_R(0.0);
  }
  aof_real objective = aofC0Objective(C0, AOF_SAMPLE_PASS);
  aof_real mu = AOF_R(1.0e-3);
  for (int iteration = 0; iteration < AOF_FIT_ITERATIONS; ++iteration) {
    aof_real jtj[9] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0),
                       AOF_R(0.0), AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
    aof_real jtr[3] = {AOF_R(0.0), AOF_R(0.0), AOF_R(0.0)};
    AOF_FOR_EACH_SAMPLE(s, w) {
      aof_real u[3] = {coverage[s + 1u], coverage[s + 2u], coverage[s + 3u]};
      aof_real ulen = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      aof_real d[3] = {C0[0] - points[s], C0[1] - points[s + 1u], C0[2] - points[s + 2u]};
      aof_real dlen = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (coverage[s] > AOF_R(0.0) && ulen > AOF_R(0.0) && dlen > AOF_R(1.0e-6)) {
        aof_real cosine = AOF_R(0.0);
        for (int i = 0; i < 3; ++i) {
          u[i] /= ulen;
          d[i] /= dlen;
          cosine += u[i] * d[i];
        }
        aof_real residual = AOF_R(1.0) - cosine;
        /* d(residual)/dC0 = -(u - (u.d) d) / |C0 - x| */
        aof_real jac[3];
        for (int i = 0; i < 3; ++i) jac[i] = -(u[i] - cosine * d[i]) / dlen;
        aofAccumulateNormal(jtj, jtr, jac, w, -residual); /* residual of the model, not the data */
      }
    }
    aof_real scale = (jtj[0] + jtj[4] + jtj[8]) / AOF_R(3.0) + AOF_R(1.0e-20);
    aof_real step[3];
    int accepted = 0;
    if (aofDampedStep(jtj, jtr, mu, AOF_R(1.0e-9) * scale, step)) {
      aof_real candidate[3] = {C0[0] + step[0], C0[1] + step[1], C0[2] + step[2]};
      accepted = aofAcceptIfBetter(C0, candidate, aofC0Objective(candidate, AOF_SAMPLE_PASS), &objective);
    }
    if (!aofAdaptDamping(accepted, &mu)) break;
  }
  aof_real len = sqrt(C0[0] * C0[0] + C0[1] * C0[1] + C0[2] * C0[2]);
  if (!(len <= AOF_C0_MAX_RADIUS)) {
    aof_real shrink = len > AOF_R(0.0) ? AOF_C0_MAX_RADIUS / len : AOF_R(0.0);
    C0[0] *= shrink;
    C0[1] *= shrink;
    C0[2] *= shrink;
    return AOF_FIT_C0_CLAMPED;
  }
  return 0u;
}

/* Fits one stored texel: model = (a, b, c, C0x, C0y, C0z) with a, b, c for r in bounding
 * radii, valid for r in [rMin, rMax]. */
AOF_FN aof_u32 aofFitTexel(aof_real rMin, aof_real rMax, aof_real* model, aof_real* omegaRms,
                           AOF_SAMPLE_ARGS) {
  aof_real theta[3];
  aof_u32 flags = aofFitOmega(rMax, rMin / rMax, theta, omegaRms, AOF_SAMPLE_PASS);
  model[0] = theta[0] / (rMax * rMax);
  model[1] = theta[1] / rMax;
  model[2] = theta[2];
  flags |= aofFitC0(model + 3, AOF_SAMPLE_PASS);
  return flags;
}
