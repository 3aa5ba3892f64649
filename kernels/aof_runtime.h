/* The run-time half of the method, shared verbatim by the OpenCL kernels, the C++ host
 * (the CPU evaluator behind `aof query`) and the GLSL runtime (runtime_gl/shaders): the cap
 * integral Acap, the fade and the field formula. So it uses no pointers and no C casts,
 * only what C, C++, OpenCL C and GLSL 4.50 share, through the includer's macros
 * (aof_real, AOF_FN, AOF_R; GLSL also maps fabs and atan2). No include guard: the host
 * includes it once per precision. */

#define AOF_PI AOF_R(3.14159265358979323846)
#define AOF_TWO_PI AOF_R(6.28318530717958647692)
/* 1/Omega at Omega = 2 pi: the largest solid angle a point outside the convex hull can see. */
#define AOF_Q_FLOOR (AOF_R(1.0) / AOF_TWO_PI)
/* The cap integral the field formula calls: the closed form unless the includer substitutes
 * another evaluation of it (the GL runtime's look-up table). */
#ifndef AOF_ACAP
#define AOF_ACAP aofAcap
#endif

/* Cosine-weighted integral / pi of a spherical cap of solid angle Omega whose axis makes
 * cos(beta) = cb with the normal (METHOD.md, "The spherical-cap model"). Inputs are clamped
 * to the model's domain (0 <= Omega <= 2 pi, |cb| <= 1); the result lies in [0, 1]. */
AOF_FN aof_real aofAcap(aof_real Omega, aof_real cb) {
  aof_real h = Omega / AOF_TWO_PI; /* 1 - cos(alpha) */
  h = h < AOF_R(0.0) ? AOF_R(0.0) : (h > AOF_R(1.0) ? AOF_R(1.0) : h);
  cb = cb < AOF_R(-1.0) ? AOF_R(-1.0) : (cb > AOF_R(1.0) ? AOF_R(1.0) : cb);
  aof_real s2 = h * (AOF_R(2.0) - h); /* sin^2(alpha) without cancellation for small caps */
  if (!(s2 > AOF_R(0.0))) {
    return AOF_R(0.0);
  }
  if (cb * cb >= s2) {
    return cb > AOF_R(0.0) ? cb * s2 : AOF_R(0.0);
  }
  aof_real sb = sqrt(AOF_R(1.0) - cb * cb); /* > 0: cb^2 < s2 <= 1 */
  aof_real x = (AOF_R(1.0) - h) / sqrt(s2); /* cot(alpha) = sqrt(1/s2 - 1) */
  aof_real y = -x * cb / sb;
  y = y < AOF_R(-1.0) ? AOF_R(-1.0) : (y > AOF_R(1.0) ? AOF_R(1.0) : y);
  aof_real q = sb * sqrt(AOF_R(1.0) - y * y);
  aof_real A = ((cb * acos(y) - x * q) * s2 + atan2(q, x)) / AOF_PI;
  return A < AOF_R(0.0) ? AOF_R(0.0) : (A > AOF_R(1.0) ? AOF_R(1.0) : A);
}

/* 1 at r <= rNear, 0 at r >= rFar, smooth in between (GLSL's smoothstep is undefined for
 * edge0 > edge1, so the fade is written as 1 - smoothstep(rNear, rFar, r)). */
AOF_FN aof_real aofFade(aof_real r, aof_real rNear, aof_real rFar) {
  if (r >= rFar) return AOF_R(0.0);
  if (r <= rNear) return AOF_R(1.0);
  aof_real t = (r - rNear) / (rFar - rNear);
  return AOF_R(1.0) - t * t * (AOF_R(3.0) - AOF_R(2.0) * t);
}

/* Sheet fields (a flat or nearly flat occluder with unit plane normal N, docs/BAKE.md): the
 * field of a sheet is not smooth across its plane (outside its outline Omega grows like
 * |height| from 0 in the plane), so a cube map blurs it there by a texel. Its cube map is
 * stored in remapped directions instead, which spread the directions near the plane: a
 * direction whose elevation sine is s = w.N is looked up at elevation sine
 * sign(s) |s|^(1 / AOF_SHEET_EXPONENT), its azimuth kept. The first texel row beside the
 * plane then holds directions within (1 / faceSize)^AOF_SHEET_EXPONENT of it. */
#define AOF_SHEET_EXPONENT AOF_R(4.0)

/* The looked-up elevation sine of a direction with elevation sine s above the sheet. */
AOF_FN aof_real aofSheetLookupSine(aof_real s) {
  aof_real magnitude = pow(fabs(s) < AOF_R(1.0) ? fabs(s) : AOF_R(1.0), AOF_R(1.0) / AOF_SHEET_EXPONENT);
  return s < AOF_R(0.0) ? -magnitude : magnitude;
}

/* The inverse: the elevation sine whose look-up is at elevation sine sLookup (the bake
 * places a stored texel's samples along it). */
AOF_FN aof_real aofSheetSampleSine(aof_real sLookup) {
  aof_real magnitude = pow(fabs(sLookup) < AOF_R(1.0) ? fabs(sLookup) : AOF_R(1.0), AOF_SHEET_EXPONENT);
  return sLookup < AOF_R(0.0) ? -magnitude : magnitude;
}

/* The factor on a direction's in-plane part that keeps the looked-up direction unit:
 * sqrt(1 - lookup^2) / sqrt(1 - s^2) with lookup = aofSheetLookupSine(s), which the caller
 * has (1 at the poles, where the in-plane part is 0 anyway). */
AOF_FN aof_real aofSheetLookupScale(aof_real s, aof_real lookup) {
  aof_real below = AOF_R(1.0) - s * s;
  return below > AOF_R(1.0e-12) ? sqrt(fmax(AOF_R(1.0) - lookup * lookup, AOF_R(0.0)) / below) : AOF_R(1.0);
}

/* The distance beyond the hull (bounding radii) over which the Omega model's near terms fall
 * off (aofOmegaNearTerm); stored in every field file from format version 6 (docs/FORMAT.md). */
#define AOF_OMEGA_NEAR_SCALE 0.05

/* The Omega model's near variable v at distance r along a direction whose hull distance is r0.
 * With the near scale k > 0 (format version 6), v = k / (k + r - r0): 1 at the hull, falling
 * within a few k of it, dimensionless, so its coefficients stay O(1) (fp16). With k = 0 (files
 * of format versions 3 to 5), v = 1 / r, their single extra term d / r. */
AOF_FN aof_real aofOmegaNearTerm(aof_real r, aof_real r0, aof_real nearScale) {
  if (nearScale > AOF_R(0.0)) {
    aof_real beyond = r > r0 ? r - r0 : AOF_R(0.0);
    return nearScale / (nearScale + beyond);
  }
  return r > AOF_R(0.0) ? AOF_R(1.0) / r : AOF_R(0.0);
}

/* Omega of the radial model at rc, Omega~ = 1 / (a r^2 + b r + c + d v + e v^2) with v =
 * aofOmegaNearTerm(rc, r0, nearScale), clamped to the valid range (0, 2 pi]. METHOD.md's model
 * is d = e = 0; the near terms follow Omega where faces come into view close to the hull, which
 * three far-field terms smooth over (docs/BAKE.md, "Radial model"). Files before version 6
 * have e = 0 and v = 1 / r. rc is the receiver's distance, never below r0, so v is finite. */
AOF_FN aof_real aofModelOmega(aof_real a, aof_real b, aof_real c, aof_real d, aof_real e, aof_real rc, aof_real r0,
                              aof_real nearScale) {
  aof_real v = aofOmegaNearTerm(rc, r0, nearScale);
  aof_real q = (a * rc + b) * rc + c + (d + e * v) * v;
  return q > AOF_Q_FLOOR ? AOF_R(1.0) / q : AOF_TWO_PI;
}

/* The distance beyond the hull (bounding radii) over which the bake's direction model moves
 * from the centre seen at the hull to the far field's (aofCentreDrift); stored in every field
 * file from format version 5 (docs/FORMAT.md). */
#define AOF_CENTRE_DRIFT_SCALE 0.04
/* The second drift's reach (format version 6, C2; a constant of the format, not stored): the
 * centre also moves over the middle distances, where, seen from a line through the ground
 * beside an occluder, n . Upsilon climbs between the samples 0.2 and 0.7 beyond the hull, and
 * one centre fixed beyond the first drift's reach follows that only at the samples
 * (docs/ACCURACY.md, "The radial model's form, line by line"). */
#define AOF_CENTRE_DRIFT_FAR_SCALE 0.3

/* The direction model's weight on C1 at distance r along a direction whose hull distance is
 * r0: Upsilon~(w, r) = normalize(C0 + C1 g(r) - r w). METHOD.md's model is C1 = 0, one centre
 * C0 for every distance; the centre of occlusion seen from a radial line moves as the line
 * nears the surface, and a single C0 tilts contact shadows' caps away from the ground
 * (docs/BAKE.md, "Direction model"). With the drift scale k > 0 (format version 5),
 * g = k / (k + r - r0) - 1: the centre moves within a few k of the hull and is C0 - C1 beyond;
 * with k = 0 (files of format versions 3 and 4), g = 1 / (1 + r) - 1 / (1 + r0), whose centre
 * kept moving out to r_far and, fitted as one straight path, sat too low in the middle
 * distances, where contact shadows are. Either way g is 0 at the hull, so C0 is the centre seen
 * from there, a point near the occluder that fp16 keeps well, and g is finite for r0 = 0.
 * Format version 6 adds a second drift, C2 g'(r) with g' this formula at the reach
 * AOF_CENTRE_DRIFT_FAR_SCALE (C2 = 0 in older files). */
AOF_FN aof_real aofCentreDrift(aof_real r, aof_real r0, aof_real driftScale) {
  if (driftScale > AOF_R(0.0)) {
    aof_real beyond = r > r0 ? r - r0 : AOF_R(0.0);
    return driftScale / (driftScale + beyond) - AOF_R(1.0);
  }
  return AOF_R(1.0) / (AOF_R(1.0) + r) - AOF_R(1.0) / (AOF_R(1.0) + r0);
}

/* A sheet's outline (docs/BAKE.md, "Sheets"): where a file stores none (format versions 1 to 3)
 * the runtime takes it as a polygon of this many points in the sheet's plane, at equal
 * azimuths, each at the distance r0 of the in-plane direction (the 2-D convex hull of the
 * sheet's vertices). */
#define AOF_SHEET_OUTLINE_VERTICES 48
/* A receiver this close to a sheet's plane (field units) sees its region edge-on: A = 0 (the
 * horizon line of the Lambert sum would pass through it). */
#define AOF_SHEET_PLANE_TOLERANCE 1.0e-7
/* The most boundary edges a sheet's region has (files of format version 4 on). */
#define AOF_SHEET_MAX_EDGES 128

/* Lambert's formula for one edge (a, b) of a polygon, both relative to the receiver: the
 * edge's part of 2 pi A for the unit normal n, the angle the edge subtends times the cosine
 * between n and the normal of the plane through the receiver and the edge. */
AOF_FN aof_real aofLambertEdge(aof_real ax, aof_real ay, aof_real az, aof_real bx, aof_real by,
                               aof_real bz, aof_real nx, aof_real ny, aof_real nz) {
  aof_real cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
  aof_real len = sqrt(cx * cx + cy * cy + cz * cz);
  if (!(len > AOF_R(1.0e-30))) {
    return AOF_R(0.0);
  }
  return atan2(len, ax * bx + ay * by + az * bz) * (nx * cx + ny * cy + nz * cz) / len;
}

/* One boundary edge (a, b) of a flat region (relative to the receiver; the region on the same
 * side of every edge), clipped to n's side of the receiver's tangent plane: its part of 2 pi A.
 * The clipped region's boundary also runs along the horizon line, where the sheet's plane
 * meets the tangent plane, from each point where an edge leaves n's side to one where an edge
 * comes back; such a segment's Lambert term is the angle it turns through around n, so the
 * segments together give the sum of those points' angles around n, entries counted plus and
 * exits minus, whatever the pairing: each edge adds its own crossing's, with no state, and
 * regions with holes and bays need nothing more. e: a unit vector along the horizon line (its
 * points' angles from e then stay within (-pi, pi) without wrapping). |sum| / (2 pi) over all
 * edges is the region's exact A. */
AOF_FN aof_real aofClippedEdgeOcclusion(aof_real ax, aof_real ay, aof_real az, aof_real bx,
                                        aof_real by, aof_real bz, aof_real nx, aof_real ny,
                                        aof_real nz, aof_real ex, aof_real ey, aof_real ez) {
  aof_real sa = nx * ax + ny * ay + nz * az, sb = nx * bx + ny * by + nz * bz;
  if (sa >= AOF_R(0.0) && sb >= AOF_R(0.0)) {
    return aofLambertEdge(ax, ay, az, bx, by, bz, nx, ny, nz);
  }
  if (sa < AOF_R(0.0) && sb < AOF_R(0.0)) {
    return AOF_R(0.0);
  }
  aof_real t = sa / (sa - sb);
  aof_real cx = ax + (bx - ax) * t, cy = ay + (by - ay) * t, cz = az + (bz - az) * t;
  /* The crossing's angle around n from e: atan2(n . (e x c), e . c). */
  aof_real angle = atan2(nx * (ey * cz - ez * cy) + ny * (ez * cx - ex * cz) + nz * (ex * cy - ey * cx),
                         ex * cx + ey * cy + ez * cz);
  if (sa >= AOF_R(0.0)) { /* leaves n's side at c */
    return aofLambertEdge(ax, ay, az, cx, cy, cz, nx, ny, nz) - angle;
  }
  return aofLambertEdge(cx, cy, cz, bx, by, bz, nx, ny, nz) + angle; /* comes back at c */
}

/* A sheet is thin (docs/BAKE.md, "Sheets") at a half-thickness of at most this (field units;
 * the bake's kThinSheet): its region, which leaves its walls out, then stands for it off the
 * plane outside its lens too. */
#define AOF_THIN_SHEET 0.01
/* Outside a thin sheet's lens the region takes over from the field with the receiver's height
 * above the sheet's face: not within the first of these (where its rim, which the region
 * leaves out, shows), entirely beyond the second (field units). */
#define AOF_SHEET_BAND_LOW 0.01
#define AOF_SHEET_BAND_HIGH 0.03

/* The share of a sheet's A that its region gives, the rest the field's: all inside the lens
 * (r < r0); outside it, for a thin sheet, rising smoothly with the height above its face
 * (|height| - halfThickness) across the band; none for a thick one (its walls are not in the
 * region) or one of unknown thickness (halfThickness < 0: files from before regions). */
AOF_FN aof_real aofSheetRegionWeight(aof_real r, aof_real r0, aof_real height, aof_real halfThickness) {
  if (r < r0) {
    return AOF_R(1.0);
  }
  if (halfThickness < AOF_R(0.0) || halfThickness > AOF_R(AOF_THIN_SHEET)) {
    return AOF_R(0.0);
  }
  aof_real t = (fabs(height) - halfThickness - AOF_R(AOF_SHEET_BAND_LOW)) /
               AOF_R(AOF_SHEET_BAND_HIGH - AOF_SHEET_BAND_LOW);
  t = t < AOF_R(0.0) ? AOF_R(0.0) : (t > AOF_R(1.0) ? AOF_R(1.0) : t);
  return t * t * (AOF_R(3.0) - AOF_R(2.0) * t);
}

/* A receiver's height above the sheet's face on its side, signed like `height` (its height
 * above the mid-plane): the region's Lambert sum places the region at the face. At least
 * 1e-5 (field units) from it, so that a receiver touching the face or within the sheet's
 * thickness (a floor under a rug, at its edge) sees it as a face just in front of it (well
 * clear of AOF_SHEET_PLANE_TOLERANCE, where the region is edge-on). */
AOF_FN aof_real aofSheetFaceHeight(aof_real height, aof_real halfThickness) {
  aof_real thickness = halfThickness > AOF_R(0.0) ? halfThickness : AOF_R(0.0);
  aof_real above = fabs(height) - thickness;
  above = above > AOF_R(1.0e-5) ? above : AOF_R(1.0e-5);
  return height < AOF_R(0.0) ? -above : above;
}

/* METHOD.md's run-time formula for one receiver. (a, b, c, r0, C0, C1, C2, d, e) are the filtered
 * cube-map values at x's direction (a sheet's: at its looked-up direction), driftScale and
 * nearScale the file's (aofCentreDrift, aofOmegaNearTerm); x in the field
 * frame (bounding radii, relative to o); n a unit normal; N the sheet's unit plane normal,
 * or 0 for a field that is not a sheet's; regionA the A of a sheet's region at x for n
 * (Lambert's formula, clipped to n's side) and regionWeight its share
 * (aofSheetRegionWeight), which the caller computes for a sheet only where the weight is not
 * 0. Returns A in [0, 1]; 0 beyond rFar. */
AOF_FN aof_real aofFieldOcclusion(aof_real a, aof_real b, aof_real c, aof_real r0, aof_real C0x,
                                  aof_real C0y, aof_real C0z, aof_real C1x, aof_real C1y,
                                  aof_real C1z, aof_real C2x, aof_real C2y, aof_real C2z, aof_real d, aof_real e, aof_real driftScale,
                                  aof_real nearScale, aof_real A0, aof_real p,
                                  aof_real rNear, aof_real rFar, aof_real x, aof_real y,
                                  aof_real z, aof_real nx, aof_real ny, aof_real nz,
                                  aof_real Nx, aof_real Ny, aof_real Nz, aof_real regionA,
                                  aof_real regionWeight) {
  aof_real r = sqrt(x * x + y * y + z * z);
  if (!(r < rFar)) {
    return AOF_R(0.0);
  }
  aof_real wx = AOF_R(0.0), wy = AOF_R(0.0), wz = AOF_R(1.0);
  if (r > AOF_R(0.0)) {
    wx = x / r;
    wy = y / r;
    wz = z / r;
  }
  aof_real rc = r > r0 ? r : r0;
  aof_real Omega = aofModelOmega(a, b, c, d, e, rc, r0, nearScale);
  aof_real g = aofCentreDrift(rc, r0, driftScale);
  aof_real g2 = aofCentreDrift(rc, r0, AOF_R(AOF_CENTRE_DRIFT_FAR_SCALE));
  aof_real ux = C0x + g * C1x + g2 * C2x - rc * wx, uy = C0y + g * C1y + g2 * C2y - rc * wy,
           uz = C0z + g * C1z + g2 * C2z - rc * wz;
  aof_real len = sqrt(ux * ux + uy * uy + uz * uz);
  aof_real cb;
  if (len > AOF_R(1.0e-6)) {
    cb = (nx * ux + ny * uy + nz * uz) / len;
  } else { /* the model's centre on the receiver: occlusion comes from o's side */
    cb = -(nx * wx + ny * wy + nz * wz);
  }
  aof_real A = AOF_ACAP(Omega, cb);
  if (Nx * Nx + Ny * Ny + Nz * Nz > AOF_R(0.5)) {
    /* A sheet (docs/BAKE.md): over it, inside its lens, where the radial model does not
     * reach, its region alone (regionWeight 1); off its plane outside the lens, a thin
     * sheet's region more and more. */
    A = A + regionWeight * (regionA - A);
  } else if (r < r0) {
    aof_real t = pow(r / r0, p);
    A = t * A + (AOF_R(1.0) - t) * A0;
  }
  return A * aofFade(r, rNear, rFar);
}

