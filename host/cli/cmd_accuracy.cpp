// Ground truth and error: `aof reference`, `aof points`, `aof eval`.
#include <aof/error.h>
#include <aof/accuracy.h>
#include <aof/field_io.h>
#include "util/kernel_math.h"
#include "util/log.h"
#include <aof/receiver_sets.h>
#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/render_truth.h>
#include <aof_gl/renderer.h>

#include <cstdio>
#include <functional>
#include <thread>

#include <glm/geometric.hpp>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "progress_display.h"
#include "json_forms.h"
#include "util/atomic_file.h"

namespace aof {
namespace {

void checkRays(int rays) {
  if (rays < 1 || rays > (1 << 20)) fail(ErrorKind::Usage, "--rays ", rays, " outside [1, 1048576]");
}

void printRow(const char* label, const ErrorStats& s) {
  std::printf("  %-26s %7zu %9.4f %9.4f %+9.4f %9.4f %9.4f %9.4f\n", label, s.count, s.meanReference, s.mae, s.bias,
              s.rmse, s.p95, s.max);
}

}  // namespace

void runReference(const ReferenceCommand& command) {
  checkRays(command.rays);
  checkOutputPaths({command.output}, {command.mesh, command.points});
  const Mesh mesh = loadMesh(command.mesh);
  const RayTracedOccluder occluder(mesh);
  const auto points = readPointsCsv(command.points);
  const std::vector<double> ao = groundTruthAt(occluder, points, command.rays, command.seed);
  std::string output = std::string(kPointsCsvHeader) + ",ao\n";
  char value[32];
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (const auto& field : points[i].text) output += field + ",";
    std::snprintf(value, sizeof value, "%.7g\n", ao[i]);
    output += value;
  }
  if (command.output.empty())
    std::fwrite(output.data(), 1, output.size(), stdout);
  else
    writeFileAtomically(command.output, output);
}

void runPoints(const PointsCommand& command) {
  if (command.count < 1 || command.count > 10'000'000)
    fail(ErrorKind::Usage, "--count ", command.count, " outside [1, 1e7]");
  checkOutputPaths({command.output}, {command.mesh});
  const Mesh mesh = loadMesh(command.mesh);
  writePointsCsv(command.output, makeReceiverSet(mesh, parseReceiverSet(command.set), command.count, command.seed));
}

namespace {

void printReport(const EvalReport& report, const std::string& title, bool json, nlohmann::ordered_json header) {
  if (json) {
    header["rays"] = report.rays;
    header["nearThreshold"] = report.nearThreshold;
    header["capModel"] = {{"all", statsJson(report.capModel)}, {"near", statsJson(report.capModelNear)}};
    header["field"] = {{"all", statsJson(report.field)}, {"near", statsJson(report.fieldNear)}};
    header["bakeAdds"] = {{"maeNear", report.fieldNear.mae - report.capModelNear.mae},
                          {"mae", report.field.mae - report.capModel.mae}};
    header["fieldToCapModelMaeNear"] =
        report.capModelNear.mae > 0 ? report.fieldNear.mae / report.capModelNear.mae : 0.0;
    header["groundTruthNoiseNear"] = report.groundTruthNoiseNear;
    std::printf("%s\n", header.dump(2).c_str());
    return;
  }
  std::printf("%s, %d rays per receiver; error: A - ray-traced A:\n", title.c_str(), report.rays);
  std::printf("  %-26s %7s %9s %9s %9s %9s %9s %9s\n", "", "points", "mean AO", "MAE", "bias", "RMSE", "p95", "max");
  printRow("(1) cap model, exact input", report.capModel);
  printRow("(2) baked field", report.field);
  printRow("(1) near (AO >= 0.02)", report.capModelNear);
  printRow("(2) near (AO >= 0.02)", report.fieldNear);
  std::printf(
      "  (3) the bake adds %.4f MAE near the occluder (%.4f over all points); field / cap model MAE near %.2f\n",
      report.fieldNear.mae - report.capModelNear.mae, report.field.mae - report.capModel.mae,
      report.capModelNear.mae > 0 ? report.fieldNear.mae / report.capModelNear.mae : 0.0);
  if (report.groundTruthNoiseNear >= 0)
    std::printf("  the ground truth's own noise near: about %.4f MAE (%d rays; each MAE above includes it)\n",
                report.groundTruthNoiseNear, report.rays);
}

// The receivers a render of the scene sees: field A from the GL runtime; ground truth from
// rays against every other caster (their union); the method with exact inputs: one exact
// cap per occluder, combined as the runtime combines them.
void runSceneEval(const EvalCommand& command) {
  Scene scene = loadScene(command.scene);
  applyGroundOption(scene, command.noGround);
  applyImageSize(scene, command.size);
  scene.selfOcclusion = false;  // this judges the fields: against the other objects' occlusion
  const PreparedScene prepared = prepareScene(scene, "");
  gl::SceneRenderer renderer(prepared);
  const gl::RenderOutput out = renderer.render({});
  ProgressDisplay progress("ray tracing the scene's receivers", "pixels");
  const EvalReport report = gl::evaluateRender(prepared, out, command.rays, command.seed, std::ref(progress));
  printReport(report, command.scene + ": " + std::to_string(report.points.size()) + " receiver pixels at " + command.size,
              command.json, {{"scene", command.scene}, {"size", command.size}});
}

}  // namespace

void runEval(const EvalCommand& command) {
  checkRays(command.rays);
  if (!command.scene.empty()) {
    if (!command.mesh.empty()) fail(ErrorKind::Usage, "eval: give a mesh and its field, or --scene, not both");
    runSceneEval(command);
    return;
  }
  if (command.mesh.empty() || command.field.empty())
    fail(ErrorKind::Usage, "eval: needs MESH FIELD, or --scene SCENE.json");
  const Mesh mesh = loadMesh(command.mesh);
  const Field field = readField(command.field);
  if (field.meshHash != meshHash(mesh))
    fail(ErrorKind::Input, command.field, ": baked from another mesh than ", command.mesh);
  const auto points = command.points.empty()
                          ? makeReceiverSet(mesh, parseReceiverSet(command.set), command.count, command.seed)
                          : readPointsCsv(command.points);
  const RayTracedOccluder occluder(mesh);
  const EvalReport report =
      evaluateAgainstGroundTruth(occluder, FieldEvaluator(field), points, command.rays, command.seed);
  const std::string set = command.points.empty() ? command.set : command.points;
  printReport(
      report,
      command.mesh + " with " + command.field + ", " + std::to_string(points.size()) + " receivers (" + set + ")",
      command.json, {{"meshFile", command.mesh}, {"fieldFile", command.field}, {"pointSet", set}});
}

}  // namespace aof
