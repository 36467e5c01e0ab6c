#include "hysim/core/set_valued/stick_slip_automaton.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/stick_slip_modes.hpp"
#include "hysim/core/set_valued/sticking_contacts.hpp"

namespace hysim {
namespace {

// The plant's parts of the stick/slip automaton (stick_slip_modes.hpp). u is the context's input,
// as every flow and guard receives it.
struct PlantStickSlipParts {
  Matrix A, B, G;
  Eigen::RowVectorXd H, D;  // D empty: no feedthrough
  Eigen::RowVectorXd HA, HB;  // H A and H B, so that lambda_req needs no temporary
  double HG = 0.0;
  StickSlipPoint point;
  Matrix stick_projector;  // I - G H / (H G): removes the part of xdot that would change v
  int m = 0;

  double v(ConstVectorRef x, ConstVectorRef u) const {
    double value = H.dot(x);
    if (D.size() != 0) value += D.dot(u);
    return value;
  }
  double required_multiplier(ConstVectorRef x, ConstVectorRef u) const {
    double Hxdot = HA.dot(x);
    if (m > 0) Hxdot += HB.dot(u);
    return Hxdot / HG;
  }
  // lazyProduct: for a few states Eigen's general matrix-vector kernel costs more than the sums.
  void free_flow(ConstVectorRef x, ConstVectorRef u, VectorRef xdot) const {
    xdot.noalias() = A.lazyProduct(x);
    if (m > 0) xdot.noalias() += B.lazyProduct(u);
  }
  // The projector keeps H xdot at rounding level in stick, whatever the size of the free flow.
  void stick_flow(ConstVectorRef x, ConstVectorRef u, VectorRef xdot) const {
    thread_local Vector free;
    free.resize(x.size());
    free_flow(x, u, free);
    xdot.noalias() = stick_projector.lazyProduct(free);
  }
  void free_jacobian(MatrixRef J) const { J = A; }
  // J -= slope G H, column by column: an outer-product expression would need a temporary.
  void subtract_branch_slope(double slope, MatrixRef J) const {
    for (Eigen::Index j = 0; j < J.cols(); ++j) J.col(j) -= (slope * H[j]) * G.col(0);
  }
  void stick_jacobian(MatrixRef J) const { J.noalias() = stick_projector * A; }
};

}  // namespace

StickSlipPoint stick_slip_point(std::shared_ptr<const ScalarSetValuedMap> map, std::string_view who, std::string_view advice) {
  const std::string tail = advice.empty() ? std::string() : fmt::format("; {}", advice);
  if (!map) throw ModelError(fmt::format("{}: rho is a null pointer{}", who, tail));
  const auto points = map->set_valued_points();
  if (points.size() != 1)
    throw ModelError(fmt::format("{}: {} has {} set-valued points; a stick/slip automaton needs exactly one{}", who,
                                 map->describe(), points.size(), tail));
  const Interval set = map->value(points[0]);
  if (!std::isfinite(set.lower) || !std::isfinite(set.upper))
    throw ModelError(fmt::format("{}: rho({}) = [{}, {}] is unbounded; stick needs a bounded set{}", who, points[0],
                                 set.lower, set.upper, tail));
  const double s = points[0];
  return StickSlipPoint{.map = std::move(map), .s = s, .lo = set.lower, .hi = set.upper};
}

HybridAutomaton make_stick_slip_automaton(const LureInclusion& inclusion) {
  inclusion.validate();
  const LureSystem& system = inclusion.system;
  if (inclusion.map.dimension() != 1)
    throw ModelError(fmt::format("make_stick_slip_automaton: the map has {} components; the stick/slip automaton is for "
                                 "one (l = 1): run l > 1 with ContactEventDriven or the Moreau stepper",
                                 inclusion.map.dimension()));
  auto data = std::make_shared<PlantStickSlipParts>();
  data->point = stick_slip_point(inclusion.map.component_ptr(0), "make_stick_slip_automaton");
  data->A = system.A;
  data->B = system.B;
  data->G = system.G;
  data->H = system.H.row(0);
  data->HA = data->H * system.A;
  // B may be left empty (0 x 0) for a system without input, which H (1 x n) cannot multiply.
  if (system.input_dim() > 0) data->HB = data->H * system.B;
  if (system.D.size() != 0) data->D = system.D.row(0);
  data->m = system.input_dim();
  require_sticking_contacts(inclusion, "make_stick_slip_automaton");
  data->HG = (system.H * system.G)(0, 0);
  const int n = system.state_dim();
  data->stick_projector = Matrix::Identity(n, n) - system.G * system.H / data->HG;
  const bool feedthrough = data->D.size() != 0 && data->D.lpNorm<Eigen::Infinity>() != 0.0;
  const std::string constant_input_reason =
      feedthrough ? fmt::format("the system has a feedthrough D = [{}] in v = H x + D u (make_stick_slip_automaton); "
                                "with a time-varying input lambda_req would miss d(D u)/dt, which is not supported: "
                                "give a constant input (constant_input(u)) or move u into the state",
                                fmt::join(data->D.data(), data->D.data() + data->D.size(), ", "))
                  : std::string();

  HybridAutomaton::Builder builder(n, data->m);
  if (feedthrough) builder.require_constant_input(constant_input_reason);
  add_stick_slip_modes(builder, std::shared_ptr<const PlantStickSlipParts>(std::move(data)));
  if (system.output_dim() > 0) {
    builder.set_output(system.output_dim(), [C = system.C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) {
      y.noalias() = C * x;
    });
  }
  return builder.build();
}

}  // namespace hysim
