#pragma once
// A sampled signal: the values of a few channels at increasing times. Sensor models, the
// differentiator and the filter take one and return a new one.
//
//   Signal x{.time = t, .values = X};      // X is channels x samples, X.col(k) at t[k]
//   x.validate("encoder");                  // ArgumentError naming "encoder" if malformed
//   Signal upper = x.channel(0);
#include <string>

#include "hysim/core/types.hpp"

namespace hysim::experiments {

/// Channels sampled at common, strictly increasing times: values.col(k) holds every channel at time[k].
struct Signal {
  Vector time;    ///< strictly increasing
  Matrix values;  ///< channels x samples

  Eigen::Index samples() const { return time.size(); }  ///< number of sample times
  Eigen::Index channels() const { return values.rows(); }  ///< number of channels (rows of values)
  /// One channel as a one-channel signal on the same times.
  Signal channel(Eigen::Index i) const;
  /// Throws ArgumentError naming `what` unless values has time.size() columns, at least one
  /// sample, every number is finite and the times increase strictly.
  void validate(const std::string& what) const;
  /// The median step; ArgumentError naming `what` when it is not uniform to within `tolerance`
  /// (relative) or has fewer than two samples.
  double uniform_step(const std::string& what, double tolerance = 1e-6) const;
};

}  // namespace hysim::experiments
