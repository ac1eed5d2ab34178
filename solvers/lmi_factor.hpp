#pragma once
// Building blocks of the LMIs sdre solves with Ipopt, which has no PSD cone: a matrix
// inequality M(y) >= 0 becomes the equality vech(M(y) - L L^T) = 0 with L lower triangular as
// extra variables. This header has the vech layout (the lower triangle column by column) and the
// exact derivatives of the term -vech(L L^T):
//     d/dL_kl  (-(L L^T)_ij)           = -([i == k] L_jl + [j == k] L_il)
//     <W, -(dL1 dL2^T + dL2 dL1^T)>    = -2 tr(W dL1 dL2^T),  so  H[(k,l),(p,q)] = -2 [l == q] W_pk
// where the multipliers lambda of the vech constraints enter as the symmetric W with
// W_ii = lambda_ii and W_ij = W_ji = lambda_ij / 2 (so that lambda . vech(C) = <W, C>).
#include <Eigen/Core>
#include <vector>

namespace sdre::detail {

// The bounds of every factor-form LMI: all variables free, every constraint vech(...) = 0.
inline void free_variables_zero_constraints(Eigen::Ref<Eigen::VectorXd> xl,
                                            Eigen::Ref<Eigen::VectorXd> xu,
                                            Eigen::Ref<Eigen::VectorXd> gl,
                                            Eigen::Ref<Eigen::VectorXd> gu) {
  xl.setConstant(-1e19);  // Ipopt's "no bound"
  xu.setConstant(1e19);
  gl.setZero();
  gu.setZero();
}

struct Vech {
  explicit Vech(int n_) : n(n_), size(n_ * (n_ + 1) / 2) {
    for (int j = 0; j < n; ++j)
      for (int i = j; i < n; ++i) {
        row.push_back(i);
        col.push_back(j);
      }
  }
  void pack(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Ref<Eigen::VectorXd> v) const {
    for (int r = 0; r < size; ++r) v(r) = m(row[r], col[r]);
  }
  Eigen::MatrixXd symmetric(const Eigen::Ref<const Eigen::VectorXd>& v) const {
    Eigen::MatrixXd m(n, n);
    for (int r = 0; r < size; ++r) m(row[r], col[r]) = m(col[r], row[r]) = v(r);
    return m;
  }
  Eigen::MatrixXd lower(const Eigen::Ref<const Eigen::VectorXd>& v) const {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (int r = 0; r < size; ++r) m(row[r], col[r]) = v(r);
    return m;
  }
  // The W of the header comment.
  Eigen::MatrixXd multipliers(const Eigen::Ref<const Eigen::VectorXd>& lambda) const {
    Eigen::MatrixXd w(n, n);
    for (int r = 0; r < size; ++r)
      w(row[r], col[r]) = w(col[r], row[r]) = (row[r] == col[r] ? lambda(r) : 0.5 * lambda(r));
    return w;
  }
  int n, size;
  std::vector<int> row, col;
};

// The term -vech(L L^T) of a vech constraint vector; L's entries are the variables
// [offset, offset + size), the constraints rows [0, size).
struct FactorTerm {
  const Vech& v;
  int offset;
  // Row (i, j) depends on L_kl iff (i == k and l <= j) or j == k.
  static bool touches(int i, int j, int k, int l) { return (i == k && l <= j) || j == k; }
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
    for (int r = 0; r < v.size; ++r)
      for (int s = 0; s < v.size; ++s)
        if (touches(v.row[r], v.col[r], v.row[s], v.col[s])) {
          rows.push_back(r);
          cols.push_back(offset + s);
        }
  }
  // Writes the values in the order of jacobian_structure(); returns how many.
  int jacobian_values(const Eigen::MatrixXd& L, double* out) const {
    int e = 0;
    for (int r = 0; r < v.size; ++r) {
      const int i = v.row[r], j = v.col[r];
      for (int s = 0; s < v.size; ++s) {
        const int k = v.row[s], l = v.col[s];
        if (touches(i, j, k, l)) out[e++] = -((i == k ? L(j, l) : 0.0) + (j == k ? L(i, l) : 0.0));
      }
    }
    return e;
  }
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
    for (int r = 0; r < v.size; ++r)
      for (int s = 0; s <= r; ++s)
        if (v.col[r] == v.col[s]) {
          rows.push_back(offset + r);
          cols.push_back(offset + s);
        }
  }
  int hessian_values(const Eigen::MatrixXd& W, double* out) const {
    int e = 0;
    for (int r = 0; r < v.size; ++r)
      for (int s = 0; s <= r; ++s)
        if (v.col[r] == v.col[s]) out[e++] = -2.0 * W(v.row[s], v.row[r]);
    return e;
  }
};

}  // namespace sdre::detail
