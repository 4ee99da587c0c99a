#pragma once
// Internal: the blocks that the library's LMI problems share. Every LMI problem of the
// library is built in analysis/lmi/, one per header, as an SdpProblem of numerics/sdp/sdp.h:
//   block_diagonal.h  the block-diagonal certificate (§7) of the certificate search;
//   optimized_edge.h  the optimized certificate's ω edge (§7), one SDP;
//   robust_edge.h     one axis's robust certified ω edge (§11), one SDP;
//   robust_margin.h   the robust certificate's decay margin at a rate α (§11);
//   ellipsoid.h       the invariant-ellipsoid peak bound (§12).
// (The Stein certificate of §10 solves a discrete Lyapunov equation, not an LMI.)
// Not installed.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// The variables of a symmetric matrix: its entries (i, j), i ≤ j.
using SymmetricEntries = std::vector<std::pair<int, int>>;

/// The upper triangle of each diagonal block [first, first + size) of a block-diagonal
/// matrix, block after block and row after row within a block.
SymmetricEntries UpperTriangleEntries(const std::vector<std::pair<int, int>>& blocks);

/// y_k > bound, as a 1×1 block of a problem with `variables` variables.
AffineLmiBlock LowerBoundBlock(double bound, int k, int variables);

/// The matrix whose entries are the first `vars.size()` variables, restricted to the diagonal
/// block [offset, offset + size) (the other entries do not enter), ≻ 0 with the margin ε of
/// the diagonal: F_k = E_ij − ε·Diag(E_ij), in low-rank form (Z = I). `variables` ≥
/// vars.size(): the later ones do not enter.
AffineLmiBlock EntriesPositiveBlock(const SymmetricEntries& vars, int offset, int size, double eps,
                                    int variables);

}  // namespace adrcert::internal
