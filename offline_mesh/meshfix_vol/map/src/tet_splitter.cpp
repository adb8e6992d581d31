#include "tet_splitter.h"

#include <algorithm>

namespace meshfix_vol_map::detail {

TetSplitter::TetSplitter(const Eigen::MatrixXi& T, const std::vector<Eigen::MatrixXd>& spaces) {
  const int nv = spaces.empty() ? (T.size() ? T.maxCoeff() + 1 : 0) : static_cast<int>(spaces[0].rows());
  star_.resize(nv);
  tets_.resize(T.rows());
  for (int t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) {
      tets_[t][k] = T(t, k);
      star_[T(t, k)].push_back(t);
    }
  pos_.resize(spaces.size());
  for (size_t s = 0; s < spaces.size(); ++s) {
    pos_[s].resize(nv);
    for (int v = 0; v < nv; ++v) pos_[s][v] = spaces[s].row(v).transpose();
  }
}

std::vector<int> TetSplitter::tets_with(const int* verts, int count) const {
  std::vector<int> out;
  for (int t : star_[verts[0]]) {
    bool all = true;
    for (int i = 1; i < count && all; ++i)
      all = std::find(tets_[t].begin(), tets_[t].end(), verts[i]) != tets_[t].end();
    if (all) out.push_back(t);
  }
  return out;
}

int TetSplitter::add_vertex(const std::vector<Eigen::Vector3d>& at) {
  for (size_t s = 0; s < pos_.size(); ++s) pos_[s].push_back(at[s]);
  star_.emplace_back();
  return static_cast<int>(star_.size()) - 1;
}

void TetSplitter::add_tet_replacing(int t, int from, int to) {
  std::array<int, 4> nt = tets_[t];
  for (int& v : nt)
    if (v == from) v = to;
  const int id = static_cast<int>(tets_.size());
  tets_.push_back(nt);
  for (int v : nt) star_[v].push_back(id);
}

void TetSplitter::replace_in_tet(int t, int from, int to) {
  for (int& v : tets_[t])
    if (v == from) v = to;
  auto& s = star_[from];
  s.erase(std::remove(s.begin(), s.end(), t), s.end());
  star_[to].push_back(t);
}

int TetSplitter::split_edge(int a, int b) {
  const int e[2] = {a, b};
  const std::vector<int> around = tets_with(e, 2);
  std::vector<Eigen::Vector3d> at(pos_.size());
  for (size_t s = 0; s < pos_.size(); ++s) at[s] = 0.5 * (pos_[s][a] + pos_[s][b]);
  const int m = add_vertex(at);
  for (int t : around) {
    add_tet_replacing(t, a, m);  // (m, b, ...) half
    replace_in_tet(t, b, m);     // (a, m, ...) half
  }
  return m;
}

int TetSplitter::split_face(int a, int b, int c) {
  const int f[3] = {a, b, c};
  const std::vector<int> around = tets_with(f, 3);
  std::vector<Eigen::Vector3d> at(pos_.size());
  for (size_t s = 0; s < pos_.size(); ++s) at[s] = (pos_[s][a] + pos_[s][b] + pos_[s][c]) / 3.0;
  const int m = add_vertex(at);
  for (int t : around) {
    add_tet_replacing(t, a, m);
    add_tet_replacing(t, b, m);
    replace_in_tet(t, c, m);
  }
  return m;
}

Eigen::MatrixXi TetSplitter::tets() const {
  Eigen::MatrixXi T(tets_.size(), 4);
  for (size_t t = 0; t < tets_.size(); ++t)
    for (int k = 0; k < 4; ++k) T(t, k) = tets_[t][k];
  return T;
}

Eigen::MatrixXd TetSplitter::positions(int space) const {
  Eigen::MatrixXd P(pos_[space].size(), 3);
  for (size_t v = 0; v < pos_[space].size(); ++v) P.row(v) = pos_[space][v].transpose();
  return P;
}

}  // namespace meshfix_vol_map::detail
