#include "hysim/models/fe_beam.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

#include "hysim/core/errors.hpp"

namespace hysim::models {
namespace {

double bending_stiffness(const FeBeamParameters& p) {
  return p.youngs_modulus_Pa * p.width_m * std::pow(p.thickness_m, 3) / 12.0;
}
double mass_per_length(const FeBeamParameters& p) { return p.density_kg_m3 * p.width_m * p.thickness_m; }

Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> free_modes(const FeBeam& beam) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> solver(beam.K, beam.M);
  if (solver.info() != Eigen::Success) throw ModelError("fe_beam: the generalised eigenproblem (K, M) did not converge");
  return solver;
}

BimodalPwlSystem second_order_system(const Matrix& M_inv, const Matrix& K, const Matrix& D, double k_nl, const Vector& h,
                                     const Vector& c) {
  const int n = static_cast<int>(K.rows());
  auto A = [&](const Matrix& stiffness) {
    Matrix out = Matrix::Zero(2 * n, 2 * n);
    out.topRightCorner(n, n).setIdentity();
    out.bottomLeftCorner(n, n) = -M_inv * stiffness;
    out.bottomRightCorner(n, n) = -M_inv * D;
    return out;
  };
  BimodalPwlSystem s;
  s.A1 = A(K + k_nl * h * h.transpose());
  s.A2 = A(K);
  s.B = Matrix::Zero(2 * n, 1);
  s.B.bottomRows(n) = M_inv * h;
  s.C = Matrix::Zero(1, 2 * n);
  s.C.leftCols(n) = c.transpose();
  s.H = Vector::Zero(2 * n);
  s.H.head(n) = h;
  s.validate();
  return s;
}

}  // namespace

void FeBeamParameters::validate() const {
  if (elements < 2 || elements % 2 != 0 || elements > 400)
    throw ArgumentError(fmt::format("FeBeamParameters: elements = {} must be even and in 2..400 (a node at mid-span)", elements));
  for (const auto& [value, name] : {std::pair{length_m, "length_m"}, std::pair{width_m, "width_m"},
                                    std::pair{thickness_m, "thickness_m"}, std::pair{youngs_modulus_Pa, "youngs_modulus_Pa"},
                                    std::pair{density_kg_m3, "density_kg_m3"}})
    if (!(value > 0.0) || !std::isfinite(value)) throw ArgumentError(fmt::format("FeBeamParameters: {} = {} must be positive", name, value));
  if (!(spring_stiffness_N_m >= 0.0) || !std::isfinite(spring_stiffness_N_m))
    throw ArgumentError(fmt::format("FeBeamParameters: spring_stiffness_N_m = {} must be >= 0", spring_stiffness_N_m));
  if (!(damping_ratio >= 0.0 && damping_ratio < 1.0))
    throw ArgumentError(fmt::format("FeBeamParameters: damping_ratio = {} must be in [0, 1)", damping_ratio));
  if (!(sensor_position > 0.0 && sensor_position < 1.0))
    throw ArgumentError(fmt::format("FeBeamParameters: sensor_position = {} must be inside (0, 1)", sensor_position));
}

FeBeam fe_beam(const FeBeamParameters& p) {
  p.validate();
  const int N = p.elements, full = 2 * (N + 1);
  const double l = p.length_m / N, EI = bending_stiffness(p), rhoA = mass_per_length(p);
  Eigen::Matrix4d ke, me;
  ke << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l, 6 * l, 2 * l * l, -6 * l, 4 * l * l;
  ke *= EI / (l * l * l);
  me << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l,
      4 * l * l;
  me *= rhoA * l / 420.0;
  Matrix K = Matrix::Zero(full, full), M = Matrix::Zero(full, full);
  for (int e = 0; e < N; ++e) {
    K.block<4, 4>(2 * e, 2 * e) += ke;
    M.block<4, 4>(2 * e, 2 * e) += me;
  }
  // Supports: pinned removes w at both ends, clamped also theta.
  std::vector<int> keep;
  for (int i = 0; i < full; ++i) {
    const int node = i / 2;
    const bool end = node == 0 || node == N;
    const bool removed = end && (i % 2 == 0 || p.supports == BeamSupports::clamped_clamped);
    if (!removed) keep.push_back(i);
  }
  const int n = static_cast<int>(keep.size());
  FeBeam beam;
  beam.parameters = p;
  beam.M.resize(n, n);
  beam.K.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      beam.M(a, b) = M(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
      beam.K(a, b) = K(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
    }
  auto dof_of_deflection = [&](int node) {
    for (int a = 0; a < n; ++a)
      if (keep[static_cast<std::size_t>(a)] == 2 * node) return a;
    throw ArgumentError(fmt::format("fe_beam: node {} has no free deflection (a support)", node));
  };
  beam.h = Vector::Unit(n, dof_of_deflection(N / 2));
  const int sensor_node = std::clamp(static_cast<int>(std::lround(p.sensor_position * N)), 1, N - 1);
  beam.c = Vector::Unit(n, dof_of_deflection(sensor_node));
  const Vector lambda = free_modes(beam).eigenvalues();
  const double w1 = std::sqrt(lambda[0]), w2 = std::sqrt(lambda[1]);
  beam.rayleigh_alpha = 2.0 * p.damping_ratio * w1 * w2 / (w1 + w2);
  beam.rayleigh_beta = 2.0 * p.damping_ratio / (w1 + w2);
  beam.D = beam.rayleigh_alpha * beam.M + beam.rayleigh_beta * beam.K;
  return beam;
}

BimodalPwlSystem FeBeam::system() const {
  return second_order_system(M.llt().solve(Matrix::Identity(dof(), dof())), K, D, parameters.spring_stiffness_N_m, h, c);
}

Vector FeBeam::free_frequencies_hz(int count) const {
  if (count < 1 || count > dof()) throw ArgumentError(fmt::format("FeBeam::free_frequencies_hz: count = {} must be in 1..{}", count, dof()));
  return free_modes(*this).eigenvalues().head(count).cwiseSqrt() / (2.0 * std::numbers::pi);
}

BimodalPwlSystem FeBeam::modal_reduction(int modes) const {
  if (modes < 1 || modes > dof()) throw ArgumentError(fmt::format("FeBeam::modal_reduction: modes = {} must be in 1..{}", modes, dof()));
  const auto solver = free_modes(*this);
  const Matrix Phi = solver.eigenvectors().leftCols(modes);  // Phi^T M Phi = I
  const Vector lambda = solver.eigenvalues().head(modes);
  const Matrix K_r = lambda.asDiagonal();
  const Matrix D_r = (rayleigh_alpha + rayleigh_beta * lambda.array()).matrix().asDiagonal();
  return second_order_system(Matrix::Identity(modes, modes), K_r, D_r, parameters.spring_stiffness_N_m, Phi.transpose() * h,
                             Phi.transpose() * c);
}

Matrix FeBeam::mode_shapes(int modes) const {
  if (modes < 1 || modes > dof()) throw ArgumentError(fmt::format("FeBeam::mode_shapes: modes = {} must be in 1..{}", modes, dof()));
  return free_modes(*this).eigenvectors().leftCols(modes);
}

double euler_bernoulli_frequency_hz(const FeBeamParameters& p, int mode) {
  p.validate();
  if (mode < 1) throw ArgumentError(fmt::format("euler_bernoulli_frequency_hz: mode = {} must be >= 1", mode));
  double beta_L = 0.0;
  if (p.supports == BeamSupports::pinned_pinned) {
    beta_L = mode * std::numbers::pi;
  } else {
    // The mode-th positive root of cos(x) cosh(x) = 1, by Newton from (2 mode + 1) pi / 2.
    beta_L = (2.0 * mode + 1.0) * std::numbers::pi / 2.0;
    for (int it = 0; it < 50; ++it) {
      const double f = std::cos(beta_L) * std::cosh(beta_L) - 1.0;
      const double df = -std::sin(beta_L) * std::cosh(beta_L) + std::cos(beta_L) * std::sinh(beta_L);
      const double step = f / df;
      beta_L -= step;
      if (std::abs(step) < 1e-15 * beta_L) break;
    }
  }
  const double L = p.length_m;
  return beta_L * beta_L / (L * L) * std::sqrt(bending_stiffness(p) / mass_per_length(p)) / (2.0 * std::numbers::pi);
}

}  // namespace hysim::models
