#!/usr/bin/env bash
# Mutation check (issue 19): applies each plausible one-line bug below to a scratch clone of
# HEAD, builds it, runs the whole suite, and prints which the suite catches. Slow (a build of
# the clone, then an incremental build and a suite run per mutation: about 30-40 minutes on
# 2 cores), so not part of .ci/run; run it before closing a change to the tests. Exit status
# 1 when a mutation survives. Usage: scripts/mutation_check.sh [NAME_SUBSTRING]
set -euo pipefail
# One compound command: bash parses it whole before running it, so editing this file (its list)
# while a check runs does not change the running check.
{
cd "$(dirname "$0")/.."
source=$(pwd)
only=${1:-}
scratch=$(mktemp -d "${TMPDIR:-/tmp}/aof-mutation.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
git clone -q --no-hardlinks "$source" "$scratch/repo"
ln -s "$(cd "$source/../shared" && pwd)" "$scratch/shared"  # the tests read ../shared/meshes
cd "$scratch/repo"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)" >/dev/null
export GALLIUM_DRIVER=llvmpipe
if ! ctest --test-dir build -j "$(nproc)" --timeout 600 >/dev/null 2>&1; then
  echo "the unmutated suite fails in the clone: nothing to check" >&2
  exit 2
fi

# name, file, exact text (occurs once), replacement: tab-separated (the texts hold '|')
mutations=$(cat <<'LIST'
A0 taken as a closed occluder's	host/src/bake/bake.cpp	const double A0 = std::clamp(centreCoverage[0] / kFourPi, 0.0, 1.0);	const double A0 = 1.0;
C0 fit skipped (C0 = o) [13b]	kernels/aof_math.h	flags |= aofFitDirection(direction, extendedModel, r0, AOF_SAMPLE_PASS);	for (int i = 0; i < 9; ++i) direction[i] = AOF_R(0.0);
direction drift ignored at run time	kernels/aof_runtime.h	aof_real g = aofCentreDrift(rc, r0, driftScale);	aof_real g = AOF_R(0.0);
drift of version 4 everywhere [13]	kernels/aof_runtime.h	if (driftScale > AOF_R(0.0)) {	if (driftScale > AOF_R(2.0)) {
reader drops the drift scale [13]	host/src/field/field_io.cpp	field.centreDriftScale = version >= 5 ? in.getAt<float>(136) : 0.0f;	field.centreDriftScale = 0.0f;
second drift ignored at run time [13b]	kernels/aof_runtime.h	aof_real g2 = aofCentreDrift(rc, r0, AOF_R(AOF_CENTRE_DRIFT_FAR_SCALE));	aof_real g2 = AOF_R(0.0);
reader drops the near scale [13b]	host/src/field/field_io.cpp	field.omegaNearScale = version >= 6 ? in.getAt<float>(140) : 0.0f;	field.omegaNearScale = 0.0f;
second drift in one-line fits [13b]	host/src/bake/bake.cpp	problem.secondDrift = settings.sampling.supersampling > 1;	problem.secondDrift = true;
GL runtime drops the drift scale [13]	runtime_gl/src/renderer.cpp	glUniform1f(location(program, "centreDriftScale"), field.centreDriftScale);	;
narrow filter drops own fine texels [13]	host/src/bake/low_pass_filter.cpp	inReach[k] = angle <= 3.0 * sigma || directionToTexel(fine.centreDirection[f], size) == texel;	inReach[k] = angle <= 3.0 * sigma;
radial near terms ignored at run time [13b]	kernels/aof_runtime.h	aof_real q = (a * rc + b) * rc + c + (d + e * v) * v;	aof_real q = (a * rc + b) * rc + c;
low-pass filter twice as wide	host/src/bake/low_pass_filter.cpp	const double sigma = settings.sampling.filterWidth * texelAngle;	const double sigma = 2.0 * settings.sampling.filterWidth * texelAngle;
Omega fit unweighted by sensitivity	kernels/aof_math.h	aof_real slope = fmax(AOF_R(1.0) - Omega / AOF_TWO_PI, AOF_R(1.0) / AOF_PI);	aof_real slope = AOF_R(1.0);
radial samples forget the hull	host/src/bake/radial_samples.cpp	radii[k] = r0 + nearest * std::pow(farthest / nearest, fraction);	radii[k] = nearest * std::pow(farthest / nearest, fraction);
coverage boxes half a texel short	kernels/coverage.cl	#define AOF_BOX_SLACK 1.0e-3f	#define AOF_BOX_SLACK -0.5f
bounding radius in normalised units	host/src/frame/field_frame.cpp	frame.boundingRadius = radius * boxScale;	frame.boundingRadius = radius;
sheet lens dropped	host/src/frame/field_frame.cpp	return lens ? std::max(hullDistance, outlineDistance / inPlaneLength) : hullDistance;	return hullDistance;
sheet region never clipped to the receiver's side	kernels/aof_runtime.h	aof_real sa = nx * ax + ny * ay + nz * az, sb = nx * bx + ny * by + nz * bz;	aof_real sa = AOF_R(1.0), sb = AOF_R(1.0);
sheet region's horizon angles dropped	kernels/aof_runtime.h	return aofLambertEdge(ax, ay, az, cx, cy, cz, nx, ny, nz) - angle;	return aofLambertEdge(ax, ay, az, cx, cy, cz, nx, ny, nz);
sheet region's lens 1 high for thin sheets	host/src/frame/field_frame.cpp	frame.lensHeight = halfThickness <= kThinSheet && !frame.sheetEdges.empty() ? kThinSheetLensHeight : kSheetLensHeight;	frame.lensHeight = kSheetLensHeight;
sheet region skipped by the GL runtime	runtime_gl/shaders/field.frag	regionA = sheetRegionOcclusion(x + (aofSheetFaceHeight(height, sheetHalfThickness) - height) * sheetNormal, n);	regionA = 0.0;
sheet region taken as its convex outline	host/src/frame/sheet_region.cpp	if (region.fill >= filledShare) {	if (true) {
sheet region only inside the lens	kernels/aof_runtime.h	if (halfThickness < AOF_R(0.0) || halfThickness > AOF_R(AOF_THIN_SHEET)) {	if (AOF_R(1.0) > AOF_R(0.0)) {
sheet region in the mid-plane, not at the face	kernels/aof_runtime.h	aof_real above = fabs(height) - thickness;	aof_real above = fabs(height);
sheet layers never detected	host/src/frame/sheet_layers.cpp	if (count < 2 || count > kMaxSheetLayers) return {};	return {};
sheet layers' overlaps counted twice	host/src/field/field_evaluator.cpp	if (from < to) {	if (false) {
sheet layers above and below summed together	host/src/field/field_evaluator.cpp	return std::min((std::fabs(sums[0]) + std::fabs(sums[1])) / kTwoPi, 1.0f);	return std::min(std::fabs(sums[0] + sums[1]) / kTwoPi, 1.0f);
sheet layers skipped by the GL runtime	runtime_gl/shaders/field.frag	visibility = vec4(1.0 - layeredOcclusion(x, n) * aofFade(r, rNear, rFar));	visibility = vec4(1.0);
Acap without the cosine	kernels/aof_runtime.h	return cb > AOF_R(0.0) ? cb * s2 : AOF_R(0.0);	return cb > AOF_R(0.0) ? s2 : AOF_R(0.0);
fade linear instead of smooth	kernels/aof_runtime.h	return AOF_R(1.0) - t * t * (AOF_R(3.0) - AOF_R(2.0) * t);	return AOF_R(1.0) - t;
inside blend ignores p	kernels/aof_runtime.h	aof_real t = pow(r / r0, p);	aof_real t = r / r0;
bilinear look-up takes the wrong neighbour	host/src/field/field_evaluator.cpp	texel(face, static_cast<int>(column) + 1, static_cast<int>(row), corner[1]);	texel(face, static_cast<int>(column), static_cast<int>(row) + 1, corner[1]);
GL shader halves A	runtime_gl/shaders/field.frag	visibility = vec4(1.0 - A);	visibility = vec4(1.0 - 0.5 * A);
reader takes rFar as rNear	host/src/field/field_io.cpp	field.rNear = settings.rNear;	field.rNear = settings.rFar;
reader skips the checksum	host/src/field/field_io.cpp	if (XXH3_64bits(bytes.data(), bytes.size() - kChecksumBytes) != storedChecksum)	if (false)
self-occlusion counts the whole sphere	kernels/coverage.cl	    aofReduceRow(mask[r] & hemisphereRows[r],	    aofReduceRow(mask[r],
self-occlusion near pass forgets its cell's far mask	kernels/coverage.cl	    for (uint r = 0u; r < rows; ++r) mask[r] |= farMask[r];	    for (uint r = 0u; r < rows; ++r) mask[r] |= 0UL;
self-occlusion far pass not widened to the cell's normals	kernels/coverage.cl	  return pass->farPass == AOF_PASS_FAR ? 1.7320509f * pass->spread * 1.0001f + 1.0e-6f : 0.0f;	  return 0.0f;
self-occlusion far pass renders the near clusters too	kernels/coverage.cl	    } else if (fromCentre2 <= outer * outer) {	    } else if (false) {
self-occlusion twins' borders not locked	host/src/bake/occluder_clusters.cpp	                                         meshopt_SimplifyLockBorder, nullptr));	                                         0, nullptr));
self-occlusion back faces take the front's value	runtime_gl/shaders/gbuffer.frag	clamp(gl_FrontFacing ? selfOcclusion.x : selfOcclusion.y, 0.0, 1.0)	clamp(selfOcclusion.x, 0.0, 1.0)
self-occlusion reference forgets the receiver	host/src/scene/scene_ground_truth.cpp	return anyHit(pointWorld, direction, receiver) || (own && hits(static_cast<std::size_t>(receiver), above, direction));	return anyHit(pointWorld, direction, receiver);
edge-on triangles not dropped	kernels/coverage.cl	#define AOF_EDGE_ON 1.0e-5f	#define AOF_EDGE_ON 0.0f
Embree self-occlusion rays start on the surface	host/src/bake/cpu/embree_backend.cpp	      rays.tnear[k] = normal ? 1e-6f : 0.0f;	      rays.tnear[k] = 0.0f;
filter width left out of the cache key	host/src/bake/bake_settings_table.h	X(filterWidth, sampling.filterWidth, Real, 0, 4, false, true, 88,	X(filterWidth, sampling.filterWidth, Real, 0, 4, false, false, 88,
a not at fp16's precision [13c]	kernels/aof_math.h	    rounded[0] = aofHalfPrecision(theta[0] / (rScale * rScale)) * (rScale * rScale);	    rounded[0] = theta[0];
direction fit's normal equations never updated [13c]	kernels/aof_math.h	    if (stale) aofDirectionNormalEquations(direction, blocks, r0, jtj, jtr, AOF_SAMPLE_PASS);	    if (iteration == 0) aofDirectionNormalEquations(direction, blocks, r0, jtj, jtr, AOF_SAMPLE_PASS);
default payload without the fp32 fallback [13c]	host/src/field/field_io.cpp	    if (fallback) *fallback = error.what();	    throw;
--max-error counts hidden receivers [13d]	host/src/scene/scene_receivers.cpp	      if (e.reference == 1.0 && e.referenceCheck == 1.0) continue;	      ;
instances lose their shared field	host/src/scene/prepared_scene.cpp	    for (const std::size_t k : planned.objects) prepared.fields[k] = field;	    prepared.fields[planned.objects.front()] = field;
LIST
)
caught=0
survived=0
while IFS=$'\t' read -r name file from to; do
  [ -n "$name" ] || continue
  case "$name" in *"$only"*) ;; *) continue ;; esac
  if ! python3 - "$file" "$from" "$to" <<'PY'
import sys
path, old, new = sys.argv[1:4]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"{path}: the mutation's text occurs {text.count(old)} times, not once")
open(path, "w").write(text.replace(old, new))
PY
  then
    printf '%-45s %s\n' "$name" "NOT APPLIED (the source changed: update the list)"
    survived=$((survived + 1))
    continue
  fi
  # </dev/null: a test's child reading standard input would eat the rest of the list
  if ! cmake --build build --parallel "$(nproc)" >/dev/null 2>&1 </dev/null; then
    verdict="does not build"
  elif ctest --test-dir build -j "$(nproc)" --timeout 600 --stop-on-failure >/tmp/aof-mutation-ctest.$$ 2>&1 </dev/null; then
    verdict="SURVIVED"
    survived=$((survived + 1))
  else
    first=$(grep -m1 -E '\*\*\*(Failed|Timeout|Exception)' /tmp/aof-mutation-ctest.$$ | grep -oE '#[0-9]+: [^ ]+' || true)
    verdict="caught (${first:-a test failed})"
    caught=$((caught + 1))
  fi
  printf '%-45s %s\n' "$name" "$verdict"
  git checkout -q -- "$file"
done <<< "$mutations"
rm -f /tmp/aof-mutation-ctest.$$
echo "caught $caught, survived $survived"
[ "$survived" -eq 0 ]
exit
}
