#include "multi_taylor.h"

#include <algorithm>

#include "adrcert/numerics/taylor_box.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

using Eigen::Index;
using Eigen::MatrixXd;

namespace {

EnclosedMatrix Symmetric(const MatrixXd& rad) {
  return {MatrixXd::Zero(rad.rows(), rad.cols()), rad};
}

EnclosedMatrix ZeroLike(const EnclosedMatrix& m) {
  return EnclosedMatrix::Exact(MatrixXd::Zero(m.rows(), m.cols()));
}

// The linear coefficients of a combination: f(a_j, b_j) where both have one, else one(x_j)
// from the one that has it.
template <class Both, class One, class Other>
std::vector<EnclosedMatrix> Linear(const MultiTaylor& a, const MultiTaylor& b, Both both,
                                   One only_a, Other only_b) {
  std::vector<EnclosedMatrix> c(std::max(a.c1.size(), b.c1.size()));
  for (std::size_t j = 0; j < c.size(); ++j) {
    const bool ha = j < a.c1.size(), hb = j < b.c1.size();
    c[j] = ha && hb ? both(a.c1[j], b.c1[j]) : ha ? only_a(a.c1[j]) : only_b(b.c1[j]);
  }
  return c;
}

}  // namespace

MultiTaylor MultiTaylor::Constant(const EnclosedMatrix& m) { return {m, {}, ZeroLike(m)}; }

MatrixXd MultiTaylor::LinearRadius() const {
  MatrixXd s = MatrixXd::Zero(rows(), cols());
  for (const EnclosedMatrix& c : c1) s += c.mid.cwiseAbs() + c.rad;
  return s * (1.0 + RoundingGamma(static_cast<double>(c1.size()) + 1.0));
}

EnclosedMatrix MultiTaylor::Range() const {
  return {c0.mid, (c0.rad + LinearRadius() + R.rad) * kRadiusInflation};
}

MultiTaylor Multiply(const MultiTaylor& a, const MultiTaylor& b) {
  MultiTaylor out;
  out.c0 = Multiply(a.c0, b.c0);
  out.c1 = Linear(
      a, b,
      [&](const EnclosedMatrix& x, const EnclosedMatrix& y) {
        return Add(Multiply(a.c0, y), Multiply(x, b.c0));
      },
      [&](const EnclosedMatrix& x) { return Multiply(x, b.c0); },
      [&](const EnclosedMatrix& y) { return Multiply(a.c0, y); });
  // Σ_jk t_j t_k a1_j b1_k ⊂ ±(Σ|a1_j|)(Σ|b1_k|); (a_lin)·R_b, R_a·(b_lin), R_a·R_b.
  const EnclosedMatrix Sa = Symmetric(a.LinearRadius()), Sb = Symmetric(b.LinearRadius());
  const EnclosedMatrix La{a.c0.mid, a.c0.rad + Sa.rad}, Lb{b.c0.mid, b.c0.rad + Sb.rad};
  const EnclosedMatrix quad = Multiply(Sa, Sb);
  const EnclosedMatrix rem =
      Add(Add(Multiply(La, b.R), Multiply(a.R, Lb)), Multiply(a.R, b.R));
  // Every piece is symmetric about 0 (mid 0 up to the rounding of 0·x = 0): keep the radius.
  out.R = Symmetric((quad.rad + rem.rad + quad.mid.cwiseAbs() + rem.mid.cwiseAbs()) *
                    kRadiusInflation);
  return out;
}

MultiTaylor Add(const MultiTaylor& a, const MultiTaylor& b) {
  MultiTaylor out;
  out.c0 = Add(a.c0, b.c0);
  const auto same = [](const EnclosedMatrix& x) { return x; };
  out.c1 = Linear(
      a, b, [](const EnclosedMatrix& x, const EnclosedMatrix& y) { return Add(x, y); }, same,
      same);
  out.R = Symmetric((a.R.rad + b.R.rad) * kRadiusInflation);
  return out;
}

MultiTaylor Transform(const EnclosedMatrix& S, const MultiTaylor& F, const EnclosedMatrix& S2) {
  MultiTaylor out;
  out.c0 = Multiply(Multiply(S, F.c0), S2);
  for (const EnclosedMatrix& c : F.c1) out.c1.push_back(Multiply(Multiply(S, c), S2));
  const EnclosedMatrix r = Multiply(Multiply(S, F.R), S2);
  out.R = Symmetric((r.rad + r.mid.cwiseAbs()) * kRadiusInflation);
  return out;
}

void SetBlock(MultiTaylor& M, Index r, Index c, const MultiTaylor& b) {
  SetBlock(M.c0, r, c, b.c0);
  if (M.c1.size() < b.c1.size()) M.c1.resize(b.c1.size(), ZeroLike(M.c0));
  for (std::size_t j = 0; j < M.c1.size(); ++j) {
    if (M.c1[j].mid.size() == 0) M.c1[j] = ZeroLike(M.c0);
    SetBlock(M.c1[j], r, c, j < b.c1.size() ? b.c1[j] : ZeroLike(b.c0));
  }
  SetBlock(M.R, r, c, b.R);
}

void SetEntry(MultiTaylor& M, Index i, Index j, const MultiTaylor& b, Index r, Index c) {
  SetEntry(M.c0, i, j, b.c0, r, c);
  if (M.c1.size() < b.c1.size()) M.c1.resize(b.c1.size(), ZeroLike(M.c0));
  for (std::size_t k = 0; k < M.c1.size(); ++k) {
    if (M.c1[k].mid.size() == 0) M.c1[k] = ZeroLike(M.c0);
    if (k < b.c1.size()) SetEntry(M.c1[k], i, j, b.c1[k], r, c);
    else {
      M.c1[k].mid(i, j) = 0.0;
      M.c1[k].rad(i, j) = 0.0;
    }
  }
  SetEntry(M.R, i, j, b.R, r, c);
}

}  // namespace adrcert
