// Internal: the OpenMesh mesh type the project reads and simplifies with (double points).
#pragma once

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized in code inlined here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace aof {

struct OpenMeshDoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshDoubleTraits>;

}  // namespace aof
