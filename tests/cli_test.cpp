// The aof command line end to end: results, one-line errors and exit codes per category.
#include <aof/error.h>
#include <aof/presets.h>
#include <gtest/gtest.h>
#include <aof/field_io.h>
#include <aof/receiver_sets.h>
#include <sys/wait.h>
#include <csignal>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

#include "test_support.h"
#include "util/atomic_file.h"

namespace aof {
namespace {

using test::runAof;

std::size_t countLines(const std::string& text) {
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

// The last line of stderr (warnings may come before it).
std::string lastLine(const std::string& err) { return err.substr(err.rfind('\n', err.size() - 2) + 1); }

void expectOneLineError(const test::CommandResult& result, int exitCode, const std::string& fragment) {
  EXPECT_EQ(result.exitCode, exitCode) << result.err;
  EXPECT_EQ(countLines(result.err), 1u) << result.err;
  EXPECT_EQ(result.err.rfind("aof: error: ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find(fragment), std::string::npos) << result.err;
}

TEST(Cli, BakeInfoQuery) {
  test::TempDir dir;
  const auto bake =
      runAof("bake builtin:box -o " + dir.path("box.aof") + " --face-size 4 --radial-samples 4 --depth-cube 16 --fp16");
  ASSERT_EQ(bake.exitCode, 0) << bake.err;
  EXPECT_NE(bake.err.find("baked builtin:box on "), std::string::npos) << bake.err;
  EXPECT_NE(bake.err.find("96 texels"), std::string::npos) << bake.err;

  const auto info = runAof("info --json " + dir.path("box.aof"));
  ASSERT_EQ(info.exitCode, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["faceSize"], 4);
  EXPECT_EQ(json["payload"], "fp16");
  EXPECT_EQ(json["mesh"]["triangles"], 12);
  // The self-occlusion beside it (a box is convex: nothing), shown with the field and alone.
  EXPECT_NE(bake.err.find("self-occlusion of 24 shading vertices (depth cube 32, every vertex on its own)"),
            std::string::npos)
      << bake.err;
  EXPECT_EQ(json["selfOcclusion"]["shadingVertices"], 24);
  EXPECT_EQ(json["selfOcclusion"]["sides"], 1);
  EXPECT_EQ(json["selfOcclusion"]["maxA"], 0.0);
  const auto selfInfo = runAof("info " + dir.path("box.aofself"));
  ASSERT_EQ(selfInfo.exitCode, 0) << selfInfo.err;
  EXPECT_NE(selfInfo.out.find("24 shading vertices"), std::string::npos) << selfInfo.out;
  const auto noSelf = runAof("bake builtin:box -o " + dir.path("plain.aof") + " --face-size 4 --no-self");
  ASSERT_EQ(noSelf.exitCode, 0) << noSelf.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("plain.aofself")));
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("p.aof") + " --no-self --self-out " + dir.path("x")), 1,
                     "--self-out with --no-self");

  // Under the box (its bottom at y = -0.5), facing up, then far away.
  test::writeText(dir.path("points.csv"), "x,y,z,nx,ny,nz\n0,-0.55,0,0,1,0\n0,-0.55,0,0,-1,0\n0.1,-40,0,0,2,0\n");
  const auto query =
      runAof("query " + dir.path("box.aof") + " --points " + dir.path("points.csv") + " -o " + dir.path("ao.csv"));
  ASSERT_EQ(query.exitCode, 0) << query.err;
  std::istringstream rows(test::readText(dir.path("ao.csv")));
  std::string header, under, away, far;
  std::getline(rows, header);
  std::getline(rows, under);
  std::getline(rows, away);
  std::getline(rows, far);
  EXPECT_EQ(header, "x,y,z,nx,ny,nz,ao");
  EXPECT_EQ(under.rfind("0,-0.55,0,0,1,0,", 0), 0u) << under;
  const double aoUnder = std::stod(under.substr(under.rfind(',') + 1));
  EXPECT_GT(aoUnder, 0.5) << "just below a box, facing it";
  EXPECT_EQ(std::stod(away.substr(away.rfind(',') + 1)), 0.0) << "facing away";
  EXPECT_EQ(std::stod(far.substr(far.rfind(',') + 1)), 0.0) << "beyond r_far";
}

// A preset sets every bake setting; options given explicitly override it; the file and the
// JSON report record what was used.
// Self-occlusion's far field from the command line: the bunny's cells share theirs by default
// (docs/BAKE.md); --self-near-radius 0 renders everything at every vertex; absurd values and
// combinations are one-line usage errors.
TEST(Cli, SelfOcclusionNearRadius) {
  test::TempDir dir;
  const std::string bunny = test::sharedMesh("stanford-bunny.obj");
  const std::string quick = " --face-size 4 --radial-samples 3 --depth-cube 8 ";
  const auto shared = runAof("bake " + bunny + quick + "-o " + dir.path("a.aof"));
  ASSERT_EQ(shared.exitCode, 0) << shared.err;
  EXPECT_NE(shared.err.find("far field shared, 6.5 vertices per cell"), std::string::npos) << shared.err;
  const auto whole = runAof("bake " + bunny + quick + "--self-near-radius 0 --json -o " + dir.path("b.aof"));
  ASSERT_EQ(whole.exitCode, 0) << whole.err;
  EXPECT_NE(whole.err.find("every vertex on its own"), std::string::npos) << whole.err;
  EXPECT_EQ(nlohmann::json::parse(whole.out)["selfOcclusion"]["sharedFarField"], false);
  expectOneLineError(runAof("bake builtin:box" + quick + "--self-near-radius 7 -o " + dir.path("c.aof")), 1,
                     "self-occlusion near radius = 7");
  expectOneLineError(runAof("bake builtin:box" + quick + "--self-near-radius 0.3 --no-self -o " + dir.path("d.aof")), 1,
                     "--self-near-radius with --no-self");
  EXPECT_FALSE(std::filesystem::exists(dir.path("c.aof")));
}

TEST(Cli, PresetsAndExplicitOverrides) {
  test::TempDir dir;
  const auto draft = runAof("bake builtin:torus -o " + dir.path("t.aof") + " --preset draft --face-size 6 --json -q");
  ASSERT_EQ(draft.exitCode, 0) << draft.err;
  const auto report = nlohmann::json::parse(draft.out);
  const BakeSettings preset = bakePreset("draft");
  EXPECT_EQ(report["preset"], "draft");
  EXPECT_EQ(report["settings"]["faceSize"], 6);  // explicit
  EXPECT_EQ(report["settings"]["depthCube"], preset.sampling.coverageFaceSize);
  EXPECT_EQ(report["settings"]["radialSamples"], preset.sampling.radialSamples);
  EXPECT_EQ(report["settings"]["simplify"], preset.sampling.simplifyTriangles);
  EXPECT_EQ(report["bakedTriangles"], preset.sampling.simplifyTriangles);  // torus: 1152 -> 500 or fewer
  EXPECT_GT(report["meshTriangles"].get<int>(), 1000);
  const auto info = nlohmann::json::parse(runAof("info --json " + dir.path("t.aof")).out);
  EXPECT_EQ(info["faceSize"], 6);
  // The payload is fp16 unless fp32 is asked for (docs/BAKE.md, "Payload").
  EXPECT_EQ(info["payload"], "fp16");
  EXPECT_EQ(report["settings"]["fp16"], true);
  ASSERT_EQ(runAof("bake builtin:torus -o " + dir.path("t32.aof") + " --preset draft --face-size 6 --payload fp32 -q")
                .exitCode,
            0);
  EXPECT_EQ(nlohmann::json::parse(runAof("info --json " + dir.path("t32.aof")).out)["payload"], "fp32");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --payload fp8"), 1, "--payload");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --payload fp32 --fp16"), 1, "excludes");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --preset fastest"), 1, "--preset");
  // BakeSettings{} (what scenes and the library use) is the default preset.
  const BakeSettings defaults, named = bakePreset("default");
  EXPECT_EQ(defaults.faceSize, named.faceSize);
  EXPECT_EQ(defaults.sampling.supersampling, named.sampling.supersampling);
  EXPECT_EQ(defaults.sampling.radialSamples, named.sampling.radialSamples);
  EXPECT_EQ(defaults.sampling.coverageFaceSize, named.sampling.coverageFaceSize);
  EXPECT_EQ(defaults.sampling.filterWidth, named.sampling.filterWidth);
  EXPECT_EQ(defaults.sampling.simplifyTriangles, named.sampling.simplifyTriangles);
  EXPECT_THROW(bakePreset("fastest"), Error);
}

// A launch the device cannot run (out of resources, injected) is retried in smaller launches
// with the same result; when even one work-group fails, a one-line device error.
TEST(Cli, OutOfResourcesRetriesWithSmallerLaunches) {
  test::TempDir dir;
  const std::string bake = "bake builtin:box --preset draft --json -o ";
  const auto normal = runAof(bake + dir.path("a.aof"));
  ASSERT_EQ(normal.exitCode, 0) << normal.err;
  const auto retried = runAof(bake + dir.path("b.aof"), "AOF_FAULT_INJECT_LAUNCH_LIMIT=1000");
  ASSERT_EQ(retried.exitCode, 0) << retried.err;
  EXPECT_NE(retried.err.find("CL_OUT_OF_RESOURCES on a launch of 2304 sample points; retrying in launches of 1024"),
            std::string::npos)
      << retried.err;
  EXPECT_EQ(test::readText(dir.path("a.aof")), test::readText(dir.path("b.aof")));
  const auto failed = runAof(bake + dir.path("c.aof"), "AOF_FAULT_INJECT_LAUNCH_LIMIT=10");
  EXPECT_EQ(failed.exitCode, 3) << failed.err;
  EXPECT_EQ(lastLine(failed.err).rfind("aof: error: ", 0), 0u) << failed.err;
  EXPECT_NE(lastLine(failed.err).find("CL_OUT_OF_RESOURCES"), std::string::npos) << failed.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("c.aof")));
}

// No OpenCL platform at all, and a kernel that does not build: a device error (exit 3) whose
// last line says what failed; nothing is written.
TEST(Cli, MissingOpenClAndKernelBuildFailure) {
  test::TempDir dir;
  const std::string bake = "bake builtin:box --preset draft -o " + dir.path("x.aof");
  expectOneLineError(runAof(bake, "OCL_ICD_VENDORS=" + dir.path("no-vendors") + " OCL_ICD_FILENAMES="), 3,
                     "no OpenCL platform found");
  // what keeps an installed PoCL from starting or listing a device is named (issue 15); an
  // empty POCL_CACHE_DIR, which made PoCL 3.1 abort on an assertion, counts as unset
  expectOneLineError(runAof(bake, "POCL_DEVICES=bogus"), 3, "POCL_DEVICES='bogus' may name no device");
  expectOneLineError(runAof(bake, "POCL_CACHE_DIR= XDG_CACHE_HOME= HOME=/proc/nonexistent"), 3,
                     "PoCL needs a writable cache folder and /proc/nonexistent/.cache is not");
  const auto failed = runAof(bake, "AOF_FAULT_INJECT_KERNEL_ERROR=1 POCL_CACHE_DIR=" + dir.path("cache"));
  EXPECT_EQ(failed.exitCode, 3) << failed.err;
  EXPECT_EQ(lastLine(failed.err).rfind("aof: error: ", 0), 0u) << failed.err;
  EXPECT_NE(lastLine(failed.err).find("kernel build failed"), std::string::npos) << failed.err;
  EXPECT_NE(lastLine(failed.err).find("injected kernel build failure"), std::string::npos) << failed.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.aof")));
}

// The kernel binary cache: a bake writes the built program there; a later bake loads it and
// bakes the same bytes; a corrupted entry is detected (checksum), built again from source
// and replaced, and the bake still succeeds with the same field.
TEST(Cli, KernelBinaryCacheSurvivesCorruption) {
  test::TempDir dir;
  const std::string environment = "AOF_KERNEL_CACHE_DIR=" + dir.path("kernels");
  auto bake = [&](const std::string& out) {
    return runAof("bake builtin:box --preset draft -q -o " + dir.path(out), environment);
  };
  ASSERT_EQ(bake("first.aof").exitCode, 0);
  std::vector<std::filesystem::path> entries;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path("kernels"))) entries.push_back(entry.path());
  ASSERT_EQ(entries.size(), 1u);
  const std::string binary = test::readText(entries[0].string());
  ASSERT_GT(binary.size(), 1000u);
  ASSERT_EQ(bake("second.aof").exitCode, 0);
  EXPECT_EQ(test::readText(dir.path("second.aof")), test::readText(dir.path("first.aof")));
  std::string corrupted = binary;
  corrupted[corrupted.size() / 2] ^= 0x5a;
  test::writeText(entries[0].string(), corrupted);
  const auto third = bake("third.aof");
  ASSERT_EQ(third.exitCode, 0) << third.err;
  EXPECT_EQ(test::readText(dir.path("third.aof")), test::readText(dir.path("first.aof")));
  EXPECT_EQ(test::readText(entries[0].string()), binary) << "the corrupted entry is replaced";
}

TEST(Cli, ErrorsAreOneLineWithAnExitCodePerCategory) {
  test::TempDir dir;
  test::writeText(dir.path("bad.obj"), "v 0 0 0\nf 1 2 3\n");
  expectOneLineError(runAof("bake " + dir.path("bad.obj") + " -o " + dir.path("x.aof")), 2,
                     "bad.obj:2: vertex index 3 out of range");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --face-size 0"), 1,
                     "--face-size 0: is outside [1, 256]");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --r-far nan"), 1, "--r-far nan: is outside");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --radial-samples 4.5"), 1,
                     "--radial-samples 4.5: is not a whole number");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --lod maybe"), 1,
                     "--lod maybe: expected on or off");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --r-near 7 --r-far 5"), 1,
                     "rNear = 7 is beyond rFar = 5");
  expectOneLineError(runAof("bake builtin:box -o " + dir.path("x.aof") + " --device no-such-device"), 3,
                     "no OpenCL device matches");
  expectOneLineError(
      runAof("bake builtin:box -o " + dir.path("missing/x.aof") + " --face-size 2 --radial-samples 3 --depth-cube 8"),
      4, "missing/x.aof");
  test::writeText(dir.path("garbage.aof"), "not a field at all");
  expectOneLineError(runAof("info " + dir.path("garbage.aof")), 2, "truncated field file");
  ASSERT_EQ(runAof("bake builtin:box -o " + dir.path("box.aof") + " --face-size 2 --radial-samples 3 --depth-cube 8")
                .exitCode,
            0);
  test::writeText(dir.path("bad.csv"), "x,y,z,nx,ny,nz\n1,2,3,0,0,0\n");
  expectOneLineError(runAof("query " + dir.path("box.aof") + " --points " + dir.path("bad.csv")), 2,
                     "bad.csv:2: zero-length normal");
  test::writeText(dir.path("header.csv"), "x,y,z\n1,2,3\n");
  expectOneLineError(runAof("query " + dir.path("box.aof") + " --points " + dir.path("header.csv")), 2,
                     "header.csv:1: header");
  test::writeText(dir.path("word.csv"), "x,y,z,nx,ny,nz\n1,2,three,0,0,1\n");
  expectOneLineError(runAof("query " + dir.path("box.aof") + " --points " + dir.path("word.csv")), 2,
                     "word.csv:2: field 3");
  EXPECT_EQ(runAof("frobnicate").exitCode, 1);
  EXPECT_EQ(runAof("--help").exitCode, 0);
}

TEST(Cli, DevicesListsPoclAndTheDefault) {
  const auto devices = runAof("devices");
  ASSERT_EQ(devices.exitCode, 0) << devices.err;
  EXPECT_NE(devices.out.find("Portable Computing Language"), std::string::npos) << devices.out;
  EXPECT_NE(devices.out.find("default: "), std::string::npos) << devices.out;
}

}  // namespace
}  // namespace aof

namespace aof {
namespace {

const char* const kQuickScene = R"({"image": {"width": 96, "height": 64},
  "objects": [{"mesh": "builtin:box", "restOn": "ground", "bake": {"faceSize": 4, "radialSamples": 3, "depthCube": 8}}]})";

TEST(Cli, RenderWritesTheImageTheOcclusionBufferAndStats) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kQuickScene);
  const auto render = runAof("render " + dir.path("scene.json") + " -o " + dir.path("out.png") + " --ao-out " +
                             dir.path("ao.pfm") + " --frames 3 --stats --lut --fp16-textures");
  ASSERT_EQ(render.exitCode, 0) << render.err;
  EXPECT_EQ(test::readText(dir.path("out.png")).substr(1, 3), "PNG");
  const std::string pfm = test::readText(dir.path("ao.pfm"));
  EXPECT_EQ(pfm.rfind("Pf\n96 64\n-1.0\n", 0), 0u);
  EXPECT_EQ(pfm.size(), std::string("Pf\n96 64\n-1.0\n").size() + 96 * 64 * 4);
  EXPECT_NE(render.out.find("3 frames at 96x64"), std::string::npos) << render.out;
  EXPECT_NE(render.out.find("fields "), std::string::npos) << render.out;
  const auto ao = runAof("render " + dir.path("scene.json") + " -o " + dir.path("view.png") + " --mode shaded,ao");
  ASSERT_EQ(ao.exitCode, 0) << ao.err;
  EXPECT_EQ(test::readText(dir.path("view-ao.png")).substr(1, 3), "PNG") << "--mode ao writes OUT-ao.png";
}

// Progress of long work (issue 16): on a terminal, the reference's ray tracing shows one line
// redrawn in place with a count and the time left; with -q, none. (util-linux's `script`
// gives the command a terminal.)
TEST(Cli, ReferenceRaysShowProgressOnATerminal) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kQuickScene);
  const std::string render = test::aofCommandLine("render " + dir.path("scene.json") + " -o " + dir.path("r.png") +
                                                  " --size 48x32 --mode reference --rays 4");
  auto onTerminal = [&](const std::string& command) {
    const std::string log = dir.path("terminal.log");
    const std::string line = "script -qec '" + command + "' /dev/null > " + log + " 2>&1";
    EXPECT_EQ(std::system(line.c_str()), 0) << line;
    return test::readText(log);
  };
  const std::string shown = onTerminal(render);
  EXPECT_NE(shown.find("ray tracing the reference ["), std::string::npos) << shown;
  EXPECT_NE(shown.find("pixels, 0 s left)"), std::string::npos) << shown;
  EXPECT_NE(shown.find('\r'), std::string::npos) << "redrawn in place";
  const std::string quiet = onTerminal(test::aofCommandLine("-q " + render.substr(std::string(AOF_CLI_PATH).size() + 1)));
  EXPECT_EQ(quiet.find("ray tracing"), std::string::npos) << quiet;
}

TEST(Cli, RenderErrors) {
  test::TempDir dir;
  test::writeText(dir.path("bad.json"), R"({"objects": [{"mesh": "builtin:box", "scale": 0}]})");
  expectOneLineError(runAof("render " + dir.path("bad.json") + " -o " + dir.path("x.png")), 2, "objects[0].scale");
  test::writeText(dir.path("nofield.json"), R"({"objects": [{"mesh": "builtin:box", "field": "missing.aof"}]})");
  expectOneLineError(runAof("render " + dir.path("nofield.json") + " -o " + dir.path("x.png")), 2, "missing.aof");
  expectOneLineError(runAof("render " + dir.path("bad.json") + " -o " + dir.path("x.png") + " --frames 0"), 1,
                     "frames");
  test::writeText(dir.path("plain box.json"), R"({"objects": [{"mesh": "builtin:box", "casts": false}]})");
  expectOneLineError(runAof("render '" + dir.path("plain box.json") + "' -o " + dir.path("x.png") + " --size 8192x8192"),
                     1, "more pixels than a render holds");
  // No EGL vendor at all: a clear device error, not a crash.
  test::writeText(dir.path("plain.json"), R"({"objects": [{"mesh": "builtin:box", "casts": false}]})");
  expectOneLineError(runAof("render " + dir.path("plain.json") + " -o " + dir.path("x.png"),
                            "__EGL_VENDOR_LIBRARY_FILENAMES=" + dir.path("none.json")),
                     3, "no headless OpenGL 4.5 core context");
}

}  // namespace
}  // namespace aof

namespace aof {
namespace {

TEST(Cli, PointsReferenceAndEval) {
  test::TempDir dir;
  ASSERT_EQ(runAof("points builtin:sphere --set shell --count 50 -o " + dir.path("shell.csv")).exitCode, 0);
  std::istringstream rows(test::readText(dir.path("shell.csv")));
  std::string header, line;
  std::getline(rows, header);
  EXPECT_EQ(header, "x,y,z,nx,ny,nz");
  std::size_t count = 0;
  while (std::getline(rows, line)) count += !line.empty();
  EXPECT_EQ(count, 50u);
  const auto reference = runAof("reference builtin:sphere --points " + dir.path("shell.csv") + " --rays 64");
  ASSERT_EQ(reference.exitCode, 0) << reference.err;
  EXPECT_EQ(countLines(reference.out), 51u);
  EXPECT_EQ(reference.out.rfind("x,y,z,nx,ny,nz,ao\n", 0), 0u);
  ASSERT_EQ(runAof("bake builtin:sphere:subdivisions=3 -o " + dir.path("s.aof") +
                   " --face-size 4 --radial-samples 4 --depth-cube 16")
                .exitCode,
            0);
  const auto eval =
      runAof("eval builtin:sphere:subdivisions=3 " + dir.path("s.aof") + " --set ground --count 100 --rays 64 --json");
  ASSERT_EQ(eval.exitCode, 0) << eval.err;
  const auto json = nlohmann::json::parse(eval.out);
  EXPECT_EQ(json["capModel"]["all"]["points"], 100);
  EXPECT_GT(json["field"]["all"]["meanReferenceAo"].get<double>(), 0.01);
  expectOneLineError(runAof("eval builtin:box " + dir.path("s.aof")), 2, "baked from another mesh");
  expectOneLineError(runAof("points builtin:box --set moon -o " + dir.path("x.csv")), 1, "unknown point set 'moon'");
  expectOneLineError(runAof("reference builtin:box --points " + dir.path("shell.csv") + " --rays 0"), 1, "--rays 0");
}

TEST(Cli, RenderReferenceAndErrorModes) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kQuickScene);
  const auto render = runAof("render " + dir.path("scene.json") + " -o " + dir.path("a.png") +
                             " --mode shaded,reference,error --rays 16");
  ASSERT_EQ(render.exitCode, 0) << render.err;
  for (const char* name : {"a.png", "a-reference.png", "a-error.png"})
    EXPECT_EQ(test::readText(dir.path(name)).substr(1, 3), "PNG") << name;
  EXPECT_NE(render.out.find("|fields and self - reference| over "), std::string::npos) << render.out;
  const auto fieldsOnly = runAof("render " + dir.path("scene.json") + " -o " + dir.path("c.png") +
                                 " --mode error --rays 16 --no-self");
  ASSERT_EQ(fieldsOnly.exitCode, 0) << fieldsOnly.err;
  EXPECT_NE(fieldsOnly.out.find("|field - reference| over "), std::string::npos) << fieldsOnly.out;
  expectOneLineError(runAof("render " + dir.path("scene.json") + " -o " + dir.path("b.png") + " --mode xray"), 1,
                     "unknown mode 'xray'");
}

}  // namespace
}  // namespace aof

namespace aof {
namespace {

TEST(Cli, EvalOnASceneReportsTheDecomposedError) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kQuickScene);
  const auto eval = runAof("eval --scene " + dir.path("scene.json") + " --size 48x32 --rays 64 --json");
  ASSERT_EQ(eval.exitCode, 0) << eval.err;
  const auto json = nlohmann::json::parse(eval.out);
  EXPECT_GT(json["field"]["all"]["points"].get<int>(), 500);
  // The quick scene's crude field (face 4, 3 radial samples, depth cube 8) beside the box:
  // measured near the box (350 receivers, mean AO 0.073) cap model 0.0167, field 0.0226.
  const auto& near = json["field"]["near"];
  const double capMae = json["capModel"]["near"]["mae"].get<double>(), fieldMae = near["mae"].get<double>();
  EXPECT_GT(near["points"].get<int>(), 250);
  EXPECT_GT(near["meanReferenceAo"].get<double>(), 0.05);
  EXPECT_LT(capMae, 0.022);
  EXPECT_LT(fieldMae, 0.03);
  EXPECT_GT(fieldMae, capMae) << "a field this coarse adds error to the cap model's";
  EXPECT_NEAR(json["bakeAdds"]["maeNear"].get<double>(), fieldMae - capMae, 1e-9);
  EXPECT_GT(json["groundTruthNoiseNear"].get<double>(), 0.0);
  expectOneLineError(runAof("eval builtin:box"), 1, "needs MESH FIELD, or --scene");
}

}  // namespace
}  // namespace aof

namespace aof {
namespace {

// Killing a bake at any point leaves no output and no temporary file: the field is written
// only at the end, through a temporary file that SIGTERM and SIGINT remove.
TEST(Cli, InterruptedBakeLeavesNothingBehind) {
  test::TempDir dir;
  // (SIGINT cannot be tested this way: shells start background jobs with it ignored.) The
  // unsimplified bunny at face 32 and depth cube 64 without levels of detail bakes for about
  // 10 s on 2 cores: the kill at 1.5 s lands mid-bake on any machine this suite runs on (the
  // unsimplified default, once 15 s, takes under 1.5 s since the kernel of issue 12).
  for (const char* signal : {"TERM", "KILL"}) {
    const std::string command = "( " + std::string(AOF_CLI_PATH) + " -q bake " +
                                test::sharedMesh("stanford-bunny.obj") + " --simplify 0 --lod off --face-size 32 --depth-cube 64 -o " +
                                dir.path("bunny.aof") +
                                " & pid=$!; sleep 1.5; kill -" + signal + " $pid; wait $pid ) 2>/dev/null";
    const int status = std::system(command.c_str());
    // The bake was still running when the signal came: wait reports 128 + its number (a bake
    // that had already finished, or never started, would report 0 or its error code).
    const int signalNumber = std::string(signal) == "TERM" ? SIGTERM : SIGKILL;
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + signalNumber) << "SIG" << signal << ": the bake was not killed mid-run";
    std::size_t entries = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.root())) entries += !entry.path().empty();
    EXPECT_EQ(entries, 0u) << "SIG" << signal << " left files in " << dir.root();
    for (const auto& entry : std::filesystem::directory_iterator(dir.root())) std::filesystem::remove(entry.path());
  }
}

// A signal inherited as ignored stays ignored once the atomic writer installs its handlers
// (a background `aof bake SCENE &` died on its second SIGINT, issue 15); in a fresh process,
// since the handlers are installed once per process.
TEST(AtomicFileDeathTest, InheritedIgnoredSigintStaysIgnored) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  test::TempDir dir;
  EXPECT_EXIT(
      {
        std::signal(SIGINT, SIG_IGN);
        writeFileAtomically(dir.path("a.txt"), "x");
        std::raise(SIGINT);
        std::exit(std::signal(SIGINT, SIG_IGN) == SIG_IGN ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
}

// A points file's header is shown with its control bytes escaped (raw ones reached the
// terminal), and a huge but valid normal is a direction, not "zero-length" (issue 15).
TEST(PointsCsv, ControlBytesEscapedAndHugeNormalsRead) {
  test::TempDir dir;
  test::writeText(dir.path("bad.csv"), "x,y,\x1b[31mz\n");
  try {
    readPointsCsv(dir.path("bad.csv"));
    ADD_FAILURE() << "accepted";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\x1b'), std::string::npos) << message;
    EXPECT_NE(message.find("\\x1b[31mz"), std::string::npos) << message;
  }
  test::writeText(dir.path("huge.csv"), "x,y,z,nx,ny,nz\n0,0,0,1e300,0,0\n1,0,0,0,0,0\n");
  try {
    readPointsCsv(dir.path("huge.csv"));
    ADD_FAILURE() << "a zero normal accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(":3: zero-length normal"), std::string::npos) << error.what();
  }
  test::writeText(dir.path("huge.csv"), "x,y,z,nx,ny,nz\n0,0,0,1e300,0,0\n");
  EXPECT_EQ(readPointsCsv(dir.path("huge.csv")).at(0).normal, glm::dvec3(1, 0, 0));
  // an endless line is refused as it is read, not after (/dev/zero grew to 2 GB first)
  try {
    readPointsCsv("/dev/zero");
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("/dev/zero:1: line longer than 4096 bytes"), std::string::npos)
        << error.what();
  }
}

// An output never destroys anything (issue 15): naming an input or another output is a usage
// error before any work, a device or FIFO in the way is refused (exit 4), and a symlink is
// written through, so it stays a link.
TEST(Cli, OutputsNeverReplaceInputsDevicesOrLinks) {
  test::TempDir dir;
  test::writeText(dir.path("m.obj"), test::readText(test::sharedMesh("suzanne.obj")));
  const std::string mesh = test::readText(dir.path("m.obj"));
  expectOneLineError(runAof("bake " + dir.path("m.obj") + " --preset draft -o " + dir.path("m.obj")), 1,
                     "would overwrite the input");
  EXPECT_EQ(test::readText(dir.path("m.obj")), mesh);
  expectOneLineError(runAof("bake " + dir.path("m.obj") + " --preset draft -o /dev/null"), 4,
                     "/dev/null: exists and is not a regular file");
  ASSERT_EQ(runAof("bake builtin:box --preset draft -q -o " + dir.path("box.aof")).exitCode, 0);
  ASSERT_EQ(runAof("points builtin:box --count 5 -o " + dir.path("p.csv")).exitCode, 0);
  expectOneLineError(runAof("query " + dir.path("box.aof") + " --points " + dir.path("p.csv") + " -o " + dir.path("p.csv")),
                     1, "would overwrite the input");
  test::writeText(dir.path("s.json"), R"({"objects": [{"mesh": "builtin:box", "field": ")" + dir.path("box.aof") + R"("}]})");
  expectOneLineError(runAof("render " + dir.path("s.json") + " -o " + dir.path("s.json")), 1, "would overwrite the input");
  expectOneLineError(runAof("render " + dir.path("s.json") + " -o " + dir.path("x.png") + " --ao-out " + dir.path("x.png")),
                     1, "names the same file as another output");
  std::filesystem::create_symlink("real.aof", dir.path("link.aof"));
  ASSERT_EQ(runAof("bake builtin:box --preset draft -q -o " + dir.path("link.aof")).exitCode, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path("link.aof")));
  EXPECT_EQ(test::readText(dir.path("real.aof")), test::readText(dir.path("box.aof")));
}

// Standard output that cannot take what was written (a full disk) is an output error, exit
// 4, not a silent 0 (issue 15).
TEST(Cli, FullStandardOutputIsAnOutputError) {
  test::TempDir dir;
  ASSERT_EQ(runAof("bake builtin:box --preset draft -q -o " + dir.path("box.aof")).exitCode, 0);
  const std::string command = test::aofCommandLine("info --json " + dir.path("box.aof")) + " > /dev/full 2> " +
                              dir.path("err.txt");
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  const std::string err = test::readText(dir.path("err.txt"));
  EXPECT_EQ(err.rfind("aof: error: standard output: ", 0), 0u) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
}

}  // namespace
}  // namespace aof
