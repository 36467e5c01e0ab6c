#include "hysim/core/context.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

Context::Context(std::uint64_t automaton_id, std::size_t mode_count, int input_dim, ModeId mode, Vector x0, double t0)
    : automaton_id_(automaton_id), mode_count_(mode_count), input_dim_(input_dim), time_(t0), mode_(mode),
      state_(std::move(x0)) {}

void Context::set_state(const Vector& x) {
  if (x.size() != state_.size())
    throw ArgumentError(
        fmt::format("Context::set_state: state has {} entries but the automaton's state_dim is {}", x.size(), state_.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) throw ArgumentError(fmt::format("Context::set_state: x[{}] = {} is not finite", i, x[i]));
  state_ = x;
}

void Context::set_time(double t) {
  if (!std::isfinite(t)) throw ArgumentError(fmt::format("Context::set_time: t = {} is not finite", t));
  time_ = t;
}

void Context::set_mode(ModeId mode) {
  if (mode >= mode_count_)
    throw ArgumentError(fmt::format("Context::set_mode: mode {} out of range (automaton has {} modes)", mode, mode_count_));
  mode_ = mode;
}

void Context::set_input(InputSignal u, double time_scale) {
  check_input_time_scale(time_scale, "Context::set_input");
  input_ = std::move(u);
  input_time_scale_ = time_scale;
}

void Context::evaluate_input(double t, VectorRef u) const {
  if (input_) {
    input_(t, u);
  } else {
    u.setZero();
  }
}

}  // namespace hysim
