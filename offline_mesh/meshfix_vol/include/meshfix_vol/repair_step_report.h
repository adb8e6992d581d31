// What one step of the surface repair (meshfix-vol --repair) changed.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <string>

namespace meshfix_vol {

struct RepairStepReport {
  std::string name;            // "weld", "degenerate_faces", "face_orientation", "split_vertices", "holes",
                               // "split_vertices_after_holes", "orientation", "folds", "flaps"
  int count = 0;               // what the step repaired: vertices welded, faces dropped or flipped,
                               // patches with faces flipped,
                               // holes filled, components reoriented, folds unfolded, flaps smoothed
  int vertices_moved = 0;      // vertices whose position changed (welded ones: onto their partner)
  int vertices_removed = 0, vertices_added = 0;
  int faces_removed = 0, faces_added = 0;
  int faces_flipped = 0;       // faces whose winding was reversed (orientation)
  double max_displacement = 0;   // input units, over the moved vertices
  double mean_displacement = 0;  // input units, mean over the moved vertices (0 when none moved)
  std::string note;              // details ("2 holes of 3 and 5 edges", "7 vertices in 1 ring")
};

// Fills vertices_moved, max_displacement and mean_displacement from the positions before and
// after a step that only moves vertices (same rows).
inline void record_displacements(const Eigen::MatrixXd& before, const Eigen::MatrixXd& after, RepairStepReport& r) {
  double sum = 0;
  for (Eigen::Index i = 0; i < before.rows(); ++i) {
    const double d = (after.row(i) - before.row(i)).norm();
    if (d == 0) continue;
    ++r.vertices_moved;
    sum += d;
    r.max_displacement = std::max(r.max_displacement, d);
  }
  r.mean_displacement = r.vertices_moved ? sum / r.vertices_moved : 0;
}

}  // namespace meshfix_vol
