// field_query FIELD.aof X Y Z NX NY NZ: the occlusion the field's occluder casts at a receiver
// point with a unit normal (the mesh's own coordinates), through the installed library.
#include <aof/error.h>
#include <aof/field_evaluator.h>
#include <aof/field_io.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: field_query FIELD.aof X Y Z NX NY NZ\n");
    return 1;
  }
  try {
    const aof::FieldEvaluator field(aof::readField(argv[1]));
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = std::strtod(argv[2 + k], nullptr);
    std::printf("A %.6f (face %u, r_far %.3g; GLSL at %s: %s)\n",
                field.occlusion({v[0], v[1], v[2]}, {v[3], v[4], v[5]}), field.field().faceSize,
                field.field().rFar, AOFIELD_GLSL_DIR,
                std::filesystem::exists(std::string(AOFIELD_GLSL_DIR) + "/aof_runtime.h") ? "present" : "missing");
    return 0;
  } catch (const aof::Error& error) {
    std::fprintf(stderr, "field_query: %s\n", error.what());
    return 2;
  }
}
