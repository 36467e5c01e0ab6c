#pragma once
// The run-time state of an observer stepped one sample at a time next to an experiment
// (SampledPwlObserver, SampledLureObserver): the observer objects stay the same, this changes.
#include <cstddef>

#include "hysim/core/types.hpp"

namespace hysim {

/// Where a sampled observer stands: time, estimate, mode and counters, advanced by its step().
struct SampledObserverState {
  double t = 0.0;            ///< time of the estimate [s]: t0 plus one sample period per step
  Vector xhat;               ///< the estimate at t
  std::size_t mode = 0;      ///< PWL: the region of xhat; Lur'e: the phase of the map at the last step
  long steps = 0;            ///< samples processed
  long mode_switches = 0;    ///< changes of `mode` between samples (not counting the initial one)
  Vector multiplier;         ///< Lur'e only: the last w in rho(v_hat) (empty for a PWL observer)
};

}  // namespace hysim
