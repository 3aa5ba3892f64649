// Shared helpers for the tests: where test data lives, temporary folders, running the CLI.
#pragma once

#include <string>
#include <vector>

#include <aof/bake.h>

namespace aof {
struct Mesh;
}

namespace aof::test {

// The OpenCL backend (AOF_DEVICE or the default device), made once per test process.
BakeBackend& openCl();

// The fit of one stored texel from one fine texel's radial samples (4 doubles each in
// `points` and `coverage`, as FitProblem holds them), valid on [rMin, rMax], its hull
// distance r0 = rMin.
FitProblem oneTexelFit(const std::vector<double>& points, const std::vector<double>& coverage, double rMin,
                       double rMax, bool extendedModel = true);

// An open hemispherical bowl of radius 1 around the origin, opening up (+z), one sheet of
// `rings` x `segments` quads (a fan at the bottom), its faces' normals towards the outside.
Mesh hemisphericalBowl(int rings, int segments);

// Two 2 x 2 squares (two triangles each) in z = 0 and z = 0.5: parallel plates, a layered sheet.
Mesh parallelPlates();

// ../shared/meshes/NAME beside the project (CI provides it); fails the test if missing.
std::string sharedMesh(const std::string& name);
// tests/data/NAME
std::string testData(const std::string& name);

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string path(const std::string& name) const;
  const std::string& root() const { return root_; }

 private:
  std::string root_;
};

struct CommandResult {
  int exitCode = -1;
  std::string out, err;
};
// Runs the aof binary with `arguments` (a shell-quoted string), after `environment`
// assignments (VAR=value ...).
CommandResult runAof(const std::string& arguments, const std::string& environment = "");
// The shell command line runAof would run (for tests that start several at once).
std::string aofCommandLine(const std::string& arguments);

std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);

}  // namespace aof::test
