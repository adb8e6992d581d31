// Fills a TetGen input with a point set and, optionally, triangle facets.
#pragma once

#include <Eigen/Core>
#include <tetgen.h>

namespace meshfix_vol {

// in: an empty tetgenio (0-based). Points are the rows of V; each row of F (may have 0 rows)
// becomes a facet with one triangle. The tetgenio owns the allocated arrays.
void tetgen_input(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, tetgenio& in);

}  // namespace meshfix_vol
