#include "analysis/lmi/blocks.h"

namespace adrcert::internal {

using Eigen::MatrixXd;

SymmetricEntries UpperTriangleEntries(const std::vector<std::pair<int, int>>& blocks) {
  SymmetricEntries vars;
  for (const auto& [first, size] : blocks)
    for (int i = 0; i < size; ++i)
      for (int j = i; j < size; ++j) vars.emplace_back(first + i, first + j);
  return vars;
}

AffineLmiBlock LowerBoundBlock(double bound, int k, int variables) {
  AffineLmiBlock b;
  b.F0 = MatrixXd::Constant(1, 1, -bound);
  b.Fk.assign(static_cast<std::size_t>(variables), MatrixXd::Zero(1, 1));
  b.Fk[static_cast<std::size_t>(k)](0, 0) = 1.0;
  return b;
}

AffineLmiBlock EntriesPositiveBlock(const SymmetricEntries& vars, int offset, int size, double eps,
                                    int variables) {
  AffineLmiBlock b;
  b.F0 = MatrixXd::Zero(size, size);
  b.Fk.assign(static_cast<std::size_t>(variables), MatrixXd::Zero(size, size));
  // Low-rank too (Z = I: entry (i, j) is e_ie_jᵀ + e_je_iᵀ, ½·2e_ie_iᵀ on the diagonal, times
  // 1 − ε there): dense, these blocks' Gram products cost O(m²·size²) and dominate the Newton
  // step for n ≥ 4.
  b.Z = MatrixXd::Identity(size, size);
  b.terms.resize(static_cast<std::size_t>(variables));
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const int i = vars[k].first - offset, j = vars[k].second - offset;
    if (i < 0 || j < 0 || i >= size || j >= size) continue;
    MatrixXd& F = b.Fk[k];
    F(i, j) = F(j, i) = 1.0;
    F -= eps * MatrixXd(F.diagonal().asDiagonal());
    b.terms[k].push_back({i, j, i == j ? 0.5 * (1.0 - eps) : 1.0});
  }
  return b;
}

}  // namespace adrcert::internal
