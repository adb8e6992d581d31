// TetGen on an intersection-free closed surface (used by this library's tests, examples and the
// positive-winding-number comparison mesh; meshfix-vol's own pipeline has its TetGen stage in
// meshfix-vol I).
#pragma once

#include <Eigen/Core>
#include <string>

namespace meshfix_vol_map {

// V (#V x 3), F (#F x 3, outward) -> TV, T. `switches` are TetGen's (e.g. "pq1.5YQ": PLC, quality,
// no boundary Steiner points, quiet; 'Q' is added when missing). With "Y" the rows 0..#V-1 of TV
// are V unchanged. Tets are positive (det[b-a, c-a, d-a] > 0). Returns false and sets `error` when
// TetGen rejects the input.
bool tetrahedralize_surface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                            const std::string& switches, Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                            std::string& error);

// Delaunay tetrahedralization of a point set (TetGen without a PLC); same conventions.
bool tetrahedralize_points(const Eigen::MatrixXd& P, const std::string& switches,
                           Eigen::MatrixXd& TV, Eigen::MatrixXi& T, std::string& error);

}  // namespace meshfix_vol_map
