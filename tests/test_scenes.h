// Scenes shared by the GL tests.
#pragma once

namespace aof::test {

// Quick bakes: the comparison is of evaluators, not of field quality.
inline const char* const kTestScene = R"json({
  "image": {"width": 160, "height": 120},
  "camera": {"eye": [0.5, 2.2, 4.0], "target": [0.2, 0.4, 0.0], "fovY": 45},
  "ground": {"height": 0.0, "size": 10},
  "objects": [
    {"mesh": "builtin:sphere:subdivisions=2", "translation": [-0.9, 0.5, 0.1], "scale": 0.5,
     "bake": {"faceSize": 8, "radialSamples": 5, "depthCube": 16}},
    {"mesh": "builtin:box:x=0.8,y=0.8,z=0.8", "translation": [0.8, 0.4, -0.3],
     "rotation": {"axis": [0, 1, 0], "degrees": 30}, "bake": {"faceSize": 8, "radialSamples": 5, "depthCube": 16}},
    {"mesh": "builtin:torus:major=0.4,minor=0.15,segments=24", "translation": [0.8, 0.95, -0.3],
     "bake": {"faceSize": 8, "radialSamples": 5, "depthCube": 16}}
  ]
})json";

}  // namespace aof::test
