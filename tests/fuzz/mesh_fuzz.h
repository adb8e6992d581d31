// Shared checks of the mesh fuzz harnesses
// (tests/fuzz/{off,obj,ply,stl,medit,gmsh,vtk,tetgen}_fuzz.cpp). A reader given any bytes either
// returns a mesh that meets its documented contract or reports its documented error
// (meshfix_vol::MeshIoError, or false with a message naming the input); anything else (another
// exception such as std::bad_alloc or std::length_error, a crash, a sanitizer report, a hang, an
// accepted mesh that breaks the contract) is a bug.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol_map/read_surface_mesh.h"
#include "meshfix_vol_map/tet_mesh_io.h"

namespace mesh_fuzz {

// Far below the tools' default (50M): an accepted mesh above it proves the limit is not applied,
// and with it every input stays far below -rss_limit_mb=2048.
constexpr long long kMaxElements = 100000;

inline std::string bytes_of(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// An accepted mesh: `corners` columns, 1..kMaxElements rows of each, every index >= 0 and, for
// the surface readers, below #V (the tet readers leave indices >= #V to the validator).
inline void check_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& E, int corners,
                       bool indices_below_rows) {
  FUZZ_CHECK(V.cols() == 3 && E.cols() == corners);
  FUZZ_CHECK(V.rows() >= 1 && E.rows() >= 1);
  FUZZ_CHECK(V.rows() <= kMaxElements && E.rows() <= kMaxElements);
  for (Eigen::Index i = 0; i < E.size(); ++i) {
    FUZZ_CHECK(E.data()[i] >= 0);
    if (indices_below_rows) FUZZ_CHECK(E.data()[i] < V.rows());
  }
}

// A refusal names the input, as the path does for the file readers.
inline void check_message(const std::string& message, const std::string& name) {
  FUZZ_CHECK(message.compare(0, name.size(), name) == 0);
}

// Both surface readers of one format (meshfix-vol's and meshfix-check's); `name` gives the format.
inline void surface_readers(const char* name, const uint8_t* data, size_t size) {
  const std::string bytes = bytes_of(data, size);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  try {
    meshfix_vol::read_mesh_data(name, bytes, V, F, kMaxElements);
    check_mesh(V, F, 3, true);
  } catch (const meshfix_vol::MeshIoError& e) {
    check_message(e.what(), name);
  }
  std::string error;
  if (meshfix_vol_map::read_surface_mesh_text(name, bytes, V, F, error, kMaxElements))
    check_mesh(V, F, 3, true);
  else
    check_message(error, name);
}

// The validator's tet-mesh reader of one format; `name` gives the format.
inline void tet_reader(const char* name, const uint8_t* data, size_t size) {
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
  std::string error;
  if (meshfix_vol_map::read_tet_mesh_text(name, bytes_of(data, size), TV, T, error, kMaxElements))
    check_mesh(TV, T, 4, false);
  else
    check_message(error, name);
}

}  // namespace mesh_fuzz
