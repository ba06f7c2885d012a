// Weighted point-to-plane Gauss-Newton / Levenberg-Marquardt on SE(3), in double precision.
// Cost: E(T) = Σ w_i r_i², r_i = n_iᵀ(T p_i − q_i). Each step perturbs the current estimate on the left
// about the moved source centroid c: p ↦ exp([ω]×)(p − c) + c + t, so dr/dω = (p − c) × n and
// dr/dt = n. Centring decouples rotation from translation (a scan 1 km from the world origin stays well
// conditioned) and scaling ω by the lever arm L gives all six eigenvalues the same units.
#include "swicp/registration/point_to_plane_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "swicp/core/rotation.hpp"

namespace swicp::registration {
namespace {

struct Term {
  Eigen::Vector3d p;
  Eigen::Vector3d q;
  Eigen::Vector3d n;
  double w;
};

bool finite3(const float* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

std::vector<Term> usableTerms(const PointToPlaneTerms& in) {
  std::vector<Term> out;
  out.reserve(in.count);
  for (std::size_t i = 0; i < in.count; ++i) {
    const float* p = in.source_xyz + 3 * i;
    const float* q = in.target_xyz + 3 * i;
    const float* n = in.target_normal + 3 * i;
    const double w = in.weight != nullptr ? static_cast<double>(in.weight[i]) : 1.0;
    if (!(std::isfinite(w) && w > 0.0) || !finite3(p) || !finite3(q) || !finite3(n)) continue;
    const Eigen::Vector3d normal(n[0], n[1], n[2]);
    if (normal.squaredNorm() < 1e-12) continue;  // a map point without a normal constrains nothing
    out.push_back({Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(q[0], q[1], q[2]), normal, w});
  }
  return out;
}

struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  Matrix6d scores = Matrix6d::Zero();  // Σ (w r)² J Jᵀ, when asked for
  double cost = 0.0;
};

// J = [((D p − c) × n)/L ; n], r = nᵀ(D p − q); H = Σ w J Jᵀ, g = Σ w J r.
LinearSystem buildSystem(const std::vector<Term>& terms, const Eigen::Isometry3d& D, const Eigen::Vector3d& c, double L,
                         bool with_scores) {
  LinearSystem s;
  Vector6d J;
  for (const Term& t : terms) {
    const Eigen::Vector3d moved = D * t.p;
    const double r = t.n.dot(moved - t.q);
    J.head<3>() = (moved - c).cross(t.n) / L;
    J.tail<3>() = t.n;
    s.H.selfadjointView<Eigen::Upper>().rankUpdate(J, t.w);
    s.g.noalias() += (t.w * r) * J;
    s.cost += t.w * r * r;
    if (with_scores) s.scores.selfadjointView<Eigen::Upper>().rankUpdate(J, (t.w * r) * (t.w * r));
  }
  s.H = s.H.selfadjointView<Eigen::Upper>();
  s.scores = s.scores.selfadjointView<Eigen::Upper>();
  return s;
}

// PointToPlaneSolution::translation_sigma from the scores of the system whose eigen-decomposition
// solveStep() left in `out`: the sandwich H⁻¹ (Σ (w r)² J Jᵀ) H⁻¹, because the weights (class, label,
// Huber) are not inverse variances, and the root of the trace of its translation block.
double translationSigma(const Matrix6d& scores, const PointToPlaneSolution& out) {
  const Vector6d& ev = out.eigenvalues;
  if (!(ev(0) > 1e-12 * ev(5))) return std::numeric_limits<double>::infinity();
  const Matrix6d inverse = out.eigenvectors * ev.cwiseInverse().asDiagonal() * out.eigenvectors.transpose();
  const Matrix6d covariance = inverse * scores * inverse;
  return std::sqrt(std::max(0.0, covariance.bottomRightCorner<3, 3>().trace()));
}

double costAt(const std::vector<Term>& terms, const Eigen::Isometry3d& D) {
  double cost = 0.0;
  for (const Term& t : terms) {
    const double r = t.n.dot(D * t.p - t.q);
    cost += t.w * r * r;
  }
  return cost;
}

// Solves (H + λ diag H) x = −g. With a degeneracy ratio, in H's eigenbasis keeping only the
// well-constrained directions; otherwise with LDLT (falling back to the eigenbasis if H is singular).
Vector6d solveStep(const LinearSystem& s, double lambda, double ratio, PointToPlaneSolution& out) {
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(s.H);
  out.eigenvalues = eig.eigenvalues();
  out.eigenvectors = eig.eigenvectors();
  const double largest = std::max(out.eigenvalues(5), 0.0);
  auto eigenSolve = [&](double keep_ratio) {
    Vector6d x = Vector6d::Zero();
    out.degenerate = false;
    for (int k = 0; k < 6; ++k) {
      const double ev = out.eigenvalues(k);
      out.constrained[static_cast<std::size_t>(k)] = largest > 0.0 && ev > keep_ratio * largest;
      if (!out.constrained[static_cast<std::size_t>(k)]) {
        out.degenerate = true;
        continue;
      }
      const Vector6d v = out.eigenvectors.col(k);
      x += v * (-v.dot(s.g) / (ev * (1.0 + lambda)));
    }
    return x;
  };
  if (ratio > 0.0) return eigenSolve(ratio);
  Matrix6d A = s.H;
  A.diagonal() *= 1.0 + lambda;
  const Eigen::LDLT<Matrix6d> ldlt(A);
  Vector6d x = ldlt.solve(-s.g);
  const bool ok = ldlt.info() == Eigen::Success && x.allFinite() && (A * x + s.g).norm() <= 1e-6 * (s.g.norm() + 1e-12);
  for (int k = 0; k < 6; ++k)
    out.constrained[static_cast<std::size_t>(k)] = largest > 0.0 && out.eigenvalues(k) > 1e-12 * largest;
  out.degenerate = false;
  if (ok) return x;
  return eigenSolve(1e-12);  // singular: the minimum-norm step, reported as degenerate
}

Eigen::Isometry3d stepTransform(const Vector6d& x, const Eigen::Vector3d& c, double L) {
  const Eigen::Matrix3d R = swicp::rotationFromVector(x.head<3>() / L);
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.linear() = R;
  S.translation() = c - R * c + x.tail<3>();
  return S;
}

}  // namespace

PointToPlaneSolution solvePointToPlane(const PointToPlaneTerms& input, const PointToPlaneSolverOptions& options) {
  PointToPlaneSolution out;
  const std::vector<Term> terms = usableTerms(input);
  out.used_terms = terms.size();
  if (terms.empty()) return out;

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Term& t : terms) {
    centroid += t.w * t.p;
    out.weight_sum += t.w;
  }
  centroid /= out.weight_sum;
  double spread = 0.0;
  for (const Term& t : terms) spread += t.w * (t.p - centroid).squaredNorm();
  const double L = std::max(std::sqrt(spread / out.weight_sum), 1e-3);
  out.centroid = centroid;
  out.lever_arm = L;

  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  double lambda = options.levenberg_marquardt ? options.initial_lambda : 0.0;
  bool first = true;
  for (int it = 0; it < std::max(options.max_iterations, 1); ++it) {
    const Eigen::Vector3d c = D * centroid;
    const LinearSystem s = buildSystem(terms, D, c, L, first);
    const Vector6d x = solveStep(s, lambda, options.degeneracy_ratio, out);
    if (first) {
      out.initial_cost = s.cost;
      out.translation_sigma = translationSigma(s.scores, out);
    }
    first = false;
    out.iterations = it + 1;
    if (!x.allFinite()) break;
    const Eigen::Isometry3d candidate = stepTransform(x, c, L) * D;
    if (options.levenberg_marquardt) {
      if (costAt(terms, candidate) > s.cost) {
        lambda *= 10.0;  // the quadratic model over-reached: damp harder and retry from D
        if (lambda > 1e8) break;
        continue;
      }
      lambda = std::max(lambda / 10.0, 1e-12);
    }
    D = candidate;
    if (x.norm() < options.step_tolerance) break;
  }
  out.increment = D;
  out.final_cost = costAt(terms, D);
  out.valid = D.matrix().allFinite();
  if (!out.valid) out.increment = Eigen::Isometry3d::Identity();
  return out;
}

}  // namespace swicp::registration
