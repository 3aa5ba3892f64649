#include "cli.h"
#include <aof/error.h>
#include "util/log.h"

#include <CLI/CLI.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <functional>
#include <utility>
#include <vector>

#include <aof/presets.h>
#include "bake/bake_settings_table.h"
#include "mesh/simplify.h"

#include "commands.h"
#include <iostream>
#include <cstring>
#include <cerrno>

namespace aof {

namespace {

// Bake settings start from a preset; options given on the command line override it. Each
// option remembers how to take its value from the preset when it was not given.
class BakeOptions {
 public:
  BakeOptions(CLI::App& command, BakeCommand& bake) : bake_(bake) {
    command.add_option("mesh", bake.mesh, "Occluder mesh (OBJ, PLY, STL, OFF), builtin:sphere|torus|box, or a scene (JSON, glTF .gltf/.glb: bakes the fields it needs)")->required();
    command.add_option("-o,--output", bake.output, "Field file to write (.aof); not with a scene");
    presetOption_ = command.add_option("--preset", preset_, "Settings to start from: draft, default or high (docs/BENCHMARKS.md)")
        ->check(CLI::IsMember(bakePresetNames()))
        ->capture_default_str();
    // Every bake setting of the table, as --key-in-kebab-case (bake_settings_table.h).
    const BakeSettings defaults = bakePreset("default");
    std::size_t index = 0;
    forEachBakeSetting(defaults, [&](const BakeSettingInfo& info, const auto& member) {
      Given& given = given_[index++];  // CLI11 keeps the text's address: a fixed array
      given.text = settingText(info, settingNumber(member));
      given.option = command.add_option(settingFlag(info), given.text, info.help)
                         ->default_str(given.text)
                         ->type_name(typeName(info.kind));
    });
    payloadOption_ = command.add_option("--payload", bake.payload,
                                        "Field payload: fp16 (half the size) or fp32. Not given: fp16, or fp32 "
                                        "with a warning for a field holding a value fp16 cannot; given fp16: "
                                        "that is an error")
                         ->check(CLI::IsMember({"fp16", "fp32"}))
                         ->capture_default_str();
    fp16Option_ = command.add_flag("--fp16", "Same as --payload fp16, and an error where fp16 cannot hold a value")
                      ->excludes(payloadOption_);
    command.add_flag("--json", bake.json, "Print the bake's statistics as JSON on stdout");
    command.add_flag("--simplification-error", bake.measureSimplification,
                     "Measure what the simplification did to occlusion near the occluder (ray traced, ~0.1 s; "
                     "scene bakes always do)");
    command.add_option("--device", bake.device,
                       "OpenCL device: gpu, cpu, accelerator or a name substring (env AOF_DEVICE)");
    command.add_option("--cache", bake.cache, "Scene bakes: the field cache folder (default: AOF_CACHE_DIR, "
                                              "XDG_CACHE_HOME/aofield or ~/.cache/aofield)");
    command.add_flag("--force", bake.force, "Scene bakes: rebake what the cache holds");
    command.add_flag("--no-ground", bake.noGround, "Scene bakes: no ground plane, not even the one added under a glTF scene without receivers");
    command.add_flag("--no-self", bake.noSelf,
                     "No self-occlusion (the mesh's occlusion of itself at its vertices, for renders)");
    command.add_option("--self-near-radius", bake.selfNearRadius,
                       "Mesh bakes: self-occlusion renders what lies within this many bounding radii of each vertex's "
                       "cell at the vertex, and the rest once per cell (default 0.2; 0: everything at every vertex, "
                       "slower and more accurate; docs/BAKE.md)");
    command.add_option("--self-out", bake.selfOutput,
                       "Mesh bakes: the self-occlusion file (default: -o's path with the extension .aofself)");
    command.add_option("--max-error", bake.maxError,
                       "Scene bakes: per occluder, the cheapest step (draft, draft auto, default, default auto, high) "
                       "whose error against ray-traced ground truth, "
                       "estimated after its bake, is at most this (AO units)")
        ->check(CLI::Range(0.0, 1.0));
    command.add_option("--devices", bake.devices,
                       "Scene bakes: OpenCL devices to share the work, 'all' or a comma list of specs (#N, gpu, ...)");
    command.add_option("--shard-index", bake.shardIndex,
                       "Scene bakes: bake part i of N of the fields (else SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX)");
    command.add_option("--shard-count", bake.shardCount, "Scene bakes: N (else SLURM_ARRAY_TASK_COUNT)");
    command
        .add_option("--sampler,--backend", bake.backend,
                    "What computes Omega and Upsilon at the sample points: opencl (depth cubes), embree (Embree "
                    "rays through the same texel centres) or reference (plain C++ double precision)")
        ->check(CLI::IsMember({"opencl", "reference", "embree"}))
        ->capture_default_str();
  }

  // After parsing: the preset's values, then every setting given on the command line.
  void resolve() {
    bake_.settings = bakePreset(preset_);
    bake_.settingsGiven = presetOption_->count() > 0;
    bake_.payloadChosen = payloadOption_->count() > 0 || fp16Option_->count() > 0;
    if (fp16Option_->count() > 0) bake_.payload = "fp16";
    std::size_t index = 0;
    forEachBakeSetting(bake_.settings, [&](const BakeSettingInfo& info, auto& member) {
      const Given& given = given_[index++];
      if (given.option->count() == 0) return;
      bake_.settingsGiven = true;
      setSettingNumber(member, parseSetting(info, given.text));
    });
    bake_.preset = preset_;
  }

 private:
  struct Given {
    CLI::Option* option = nullptr;
    std::string text;
  };

  // What --help shows a setting's value as.
  static const char* typeName(SettingKind kind) {
    switch (kind) {
      case SettingKind::Count: return "UINT";
      case SettingKind::Real: return "FLOAT";
      case SettingKind::Triangles: return "UINT|auto";
      case SettingKind::Switch: return "{on,off}";
      case SettingKind::Decimater: return "{meshoptimizer,openmesh}";
    }
    return "TEXT";
  }

  // A setting's value as the command line writes it.
  static std::string settingText(const BakeSettingInfo& info, double value) {
    switch (info.kind) {
      case SettingKind::Switch: return value != 0 ? "on" : "off";
      case SettingKind::Decimater: return decimaterName(value);
      case SettingKind::Triangles:
        if (value == kSimplifyToResolution) return "auto";
        [[fallthrough]];
      default: {
        std::ostringstream text;
        text << value;
        return text.str();
      }
    }
  }

  // The value given for a setting; throws aof::Error (Usage) naming the flag when it is none.
  static double parseSetting(const BakeSettingInfo& info, const std::string& text) {
    auto bad = [&](const std::string& what) -> double {
      fail(ErrorKind::Usage, settingFlag(info), " ", text, ": ", what);
    };
    if (info.kind == SettingKind::Switch) {
      if (text == "on" || text == "true" || text == "1") return 1.0;
      if (text == "off" || text == "false" || text == "0") return 0.0;
      return bad("expected on or off");
    }
    if (info.kind == SettingKind::Decimater) {
      const double value = decimaterValue(text);
      return value < 0 ? bad("expected meshoptimizer or openmesh") : value;
    }
    if (info.kind == SettingKind::Triangles && text == "auto") return kSimplifyToResolution;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno == ERANGE) return bad("expected a number");
    if (const std::string problem = settingValueProblem(info, value); !problem.empty()) return bad(problem);
    return value;
  }

  BakeCommand& bake_;
  CLI::Option* presetOption_ = nullptr;
  CLI::Option* payloadOption_ = nullptr;
  CLI::Option* fp16Option_ = nullptr;
  std::string preset_ = "default";
  std::array<Given, kBakeSettingCount> given_{};
};

}  // namespace

int runCli(int argc, char** argv) {
  CLI::App app{"aofield: bake and evaluate ambient occlusion fields (Kontkanen & Laine 2005)", "aof"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags (-q) also after the subcommand
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress or summary on stderr");

  BakeCommand bake;
  auto* bakeCommand = app.add_subcommand("bake", "Bake a mesh's ambient occlusion field");
  BakeOptions bakeOptions(*bakeCommand, bake);

  std::string infoPath;
  bool infoJson = false;
  auto* infoCommand = app.add_subcommand("info", "Describe a field file");
  infoCommand->add_option("field", infoPath, "Field file")->required();
  infoCommand->add_flag("--json", infoJson, "Print JSON");

  QueryCommand query;
  auto* queryCommand = app.add_subcommand("query", "Evaluate a field at receiver points (CSV x,y,z,nx,ny,nz)");
  queryCommand->add_option("field", query.field, "Field file")->required();
  queryCommand->add_option("--points", query.points, "Receiver points CSV, mesh coordinates")->required();
  queryCommand->add_option("-o,--output", query.output, "Output CSV (default: stdout)");

  RenderCommand render;
  auto* renderCommand =
      app.add_subcommand("render", "Render a test scene with ambient occlusion fields (OpenGL, headless)");
  renderCommand->add_option("scene", render.scene, "Scene file: JSON or glTF 2.0 (.gltf, .glb), docs/SCENES.md")->required();
  renderCommand->add_option("-o,--output", render.output, "Image to write (.png)")->required();
  renderCommand->add_option("--ao-out", render.aoOutput,
                            "Also write the raw occlusion buffer (PFM, one float per pixel)");
  renderCommand->add_flag("--lut", render.lookupTable, "Cap integral from a look-up table instead of the closed form");
  renderCommand->add_flag("--fp16-textures", render.halfFloatTextures, "Upload fields as 16-bit float textures");
  renderCommand->add_option("--frames", render.frames, "Frames to render (for --stats)")->check(CLI::Range(1, 100000));
  renderCommand->add_flag("--stats", render.stats, "Print median G-buffer and field-pass GPU times");
  renderCommand->add_option("--device", render.device, "OpenCL device for fields baked on the fly");
  renderCommand->add_option("--cache", render.cache,
                            "Field cache folder: fields come from it (aof bake SCENE fills it) and are stored in it");
  renderCommand
      ->add_option("--max-error", render.maxError,
                   "With --cache: the fields aof bake SCENE --max-error E chose (give the same E)")
      ->check(CLI::Range(0.0, 1.0));
  renderCommand
      ->add_option("--mode", render.mode,
                   "shaded (fields and self-occlusion), ao (1 - A alone, white surfaces), ao-fields (the fields' "
                   "A alone), ao-self (the objects' own A alone), reference (ray-traced AO: every object, the "
                   "receiver too, unless --no-self), error (|A - reference| heat map), or a comma list: each mode "
                   "after the first writes OUT-MODE.png")
      ->capture_default_str();
  renderCommand->add_option("--size", render.size, "Image size WxH, overriding the scene's");
  renderCommand->add_flag("--no-ground", render.noGround,
                          "No ground plane, not even the one added under a glTF scene without receivers");
  renderCommand->add_flag("--no-self", render.noSelf,
                          "Fields only: no object's occlusion of itself, in the image or the reference");
  renderCommand->add_option("--rays", render.rays, "Rays per pixel for reference and error modes")
      ->check(CLI::Range(1, 65536))
      ->capture_default_str();
  renderCommand->add_option("--seed", render.seed, "Seed of the reference's rays (as eval's --seed)")
      ->capture_default_str();
  renderCommand->add_option("--error-scale", render.errorScale, "AO error at the top of the heat map's colour bar")
      ->check(CLI::Range(1e-4, 1.0))
      ->capture_default_str();

  ReferenceCommand reference;
  auto* referenceCommand = app.add_subcommand("reference", "Ray-traced ground-truth AO at receiver points (Embree)");
  referenceCommand->add_option("mesh", reference.mesh, "Occluder mesh")->required();
  referenceCommand->add_option("--points", reference.points, "Receiver points CSV, mesh coordinates")->required();
  referenceCommand->add_option("-o,--output", reference.output, "Output CSV (default: stdout)");
  referenceCommand->add_option("--rays", reference.rays, "Stratified cosine-weighted rays per receiver")
      ->capture_default_str();
  referenceCommand->add_option("--seed", reference.seed, "Jitter seed")->capture_default_str();

  PointsCommand points;
  auto* pointsCommand = app.add_subcommand("points", "Generate a standard receiver point set for a mesh");
  pointsCommand->add_option("mesh", points.mesh, "Mesh")->required();
  pointsCommand
      ->add_option("--set", points.set,
                   "ground, shell, contact (just under the object) or outer (outside the bounding sphere)")
      ->capture_default_str();
  pointsCommand->add_option("--count", points.count, "Number of points")->capture_default_str();
  pointsCommand->add_option("--seed", points.seed, "Seed")->capture_default_str();
  pointsCommand->add_option("-o,--output", points.output, "Output CSV")->required();

  EvalCommand eval;
  auto* evalCommand = app.add_subcommand("eval", "Error of a field against ray-traced ground truth, decomposed");
  evalCommand->add_option("mesh", eval.mesh, "Occluder mesh");
  evalCommand->add_option("field", eval.field, "Its field");
  evalCommand->add_option("--scene", eval.scene, "Instead: a scene's receivers, as a render of it sees them");
  evalCommand->add_option("--size", eval.size, "Render size for --scene")->capture_default_str();
  evalCommand->add_flag("--no-ground", eval.noGround, "With --scene: no ground plane (as render --no-ground)");
  evalCommand->add_option("--points", eval.points, "Receiver points CSV (default: a generated set)");
  evalCommand
      ->add_option("--set", eval.set,
                   "Generated set: ground, shell, contact (just under the object) or outer (outside the bounding sphere)")
      ->capture_default_str();
  evalCommand->add_option("--count", eval.count, "Generated points")->capture_default_str();
  evalCommand->add_option("--rays", eval.rays, "Rays per receiver (4x over the sphere for Omega)")
      ->capture_default_str();
  evalCommand->add_option("--seed", eval.seed, "Seed")->capture_default_str();
  evalCommand->add_flag("--json", eval.json, "Print JSON");

  auto* devicesCommand = app.add_subcommand("devices", "List OpenCL platforms and devices");

  std::string demoDirectory = "aof-demo", demoDevice;
  auto* demoCommand = app.add_subcommand("demo", "Bake and render the built-in demo scene");
  demoCommand->add_option("-o,--output-dir", demoDirectory, "Folder for the demo's files")->capture_default_str();
  demoCommand->add_option("--device", demoDevice, "OpenCL device (see bake --device)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::fprintf(stderr, "aof: error: %s (see aof --help)\n", error.what());
    return static_cast<int>(ErrorKind::Usage);
  }
  setQuiet(quiet);
  try {
    if (*bakeCommand) {
      bakeOptions.resolve();
      runBake(bake);
    }
    if (*infoCommand) runInfo(infoPath, infoJson);
    if (*queryCommand) runQuery(query);
    if (*renderCommand) runRender(render);
    if (*referenceCommand) runReference(reference);
    if (*pointsCommand) runPoints(points);
    if (*evalCommand) runEval(eval);
    if (*devicesCommand) runDevices();
    if (*demoCommand) runDemo(demoDirectory, demoDevice);
    // What went to standard output must have arrived (a full disk, /dev/full, a closed
    // descriptor): otherwise a redirected `query` or `info --json` would end cut short with 0.
    errno = 0;
    std::cout.flush();
    if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout)
      fail(ErrorKind::Output, "standard output: ", errno != 0 ? std::strerror(errno) : "write failed");
  } catch (const Error& error) {
    std::fprintf(stderr, "aof: error: %s\n", error.what());
    return static_cast<int>(error.kind());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "aof: error: out of memory\n");
    return static_cast<int>(ErrorKind::Input);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "aof: internal error: %s\n", error.what());
    return 70;
  }
  return 0;
}

}  // namespace aof
