#include "hysim/experiments/sensors.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/seeding.hpp"

namespace hysim::experiments {
namespace {

void check_per_channel(const Signal& signal, const Vector& v, const char* what, bool zero_allowed) {
  if (v.size() != signal.channels()) {
    throw ArgumentError(fmt::format("{}: {} entries for {} channels", what, v.size(), signal.channels()));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0.0 || (!zero_allowed && v[i] == 0.0)) {
      throw ArgumentError(fmt::format("{}: entry {} is {}, need a finite number {} 0", what, i, v[i],
                                      zero_allowed ? ">=" : ">"));
    }
  }
}

}  // namespace

Signal add_gaussian_noise(const Signal& signal, const Vector& std_dev, std::uint64_t seed) {
  signal.validate("add_gaussian_noise: signal");
  check_per_channel(signal, std_dev, "add_gaussian_noise: std_dev", true);
  Signal out = signal;
  for (Eigen::Index i = 0; i < out.channels(); ++i) {
    GaussianStream noise(stream_seed(seed, fmt::format("channel {}", i)));
    for (Eigen::Index k = 0; k < out.samples(); ++k) {
      out.values(i, k) += std_dev[i] * noise.next();
    }
  }
  return out;
}

Signal quantise(const Signal& signal, const Vector& resolution, Quantiser mode) {
  signal.validate("quantise: signal");
  check_per_channel(signal, resolution, "quantise: resolution", false);
  Signal out = signal;
  for (Eigen::Index i = 0; i < out.channels(); ++i) {
    for (Eigen::Index k = 0; k < out.samples(); ++k) {
      const double counts = out.values(i, k) / resolution[i];
      out.values(i, k) = (mode == Quantiser::round ? std::round(counts) : std::floor(counts)) * resolution[i];
    }
  }
  return out;
}

Signal sample_and_hold(const Signal& signal, double rate_hz) {
  signal.validate("sample_and_hold: signal");
  return sample_and_hold(signal, rate_hz, signal.time[0]);
}

Signal sample_and_hold(const Signal& signal, double rate_hz, double t_start) {
  signal.validate("sample_and_hold: signal");
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw ArgumentError(fmt::format("sample_and_hold: rate_hz = {} must be finite and > 0", rate_hz));
  }
  const double period = 1.0 / rate_hz;
  const double slack = 1e-9 * period;
  const double t_last = signal.time[signal.samples() - 1];
  if (!(std::isfinite(t_start) && t_start >= signal.time[0] - slack && t_start <= t_last + slack)) {
    throw ArgumentError(fmt::format("sample_and_hold: t_start = {} is outside the signal's [{}, {}]", t_start,
                                    signal.time[0], t_last));
  }
  const auto count = static_cast<Eigen::Index>(std::floor((t_last - t_start) / period + 1e-9)) + 1;
  Signal out{Vector(count), Matrix(signal.channels(), count)};
  Eigen::Index source = 0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double t = t_start + static_cast<double>(k) * period;  // not accumulated: no drift
    while (source + 1 < signal.samples() && signal.time[source + 1] <= t + slack) {
      ++source;
    }
    out.time[k] = t;
    out.values.col(k) = signal.values.col(source);
  }
  return out;
}

Signal measure(const Signal& truth, const SensorModel& sensor, std::uint64_t seed) {
  Signal out = sensor.rate_hz > 0.0 ? sample_and_hold(truth, sensor.rate_hz) : truth;
  if (sensor.rate_hz < 0.0 || !std::isfinite(sensor.rate_hz)) {
    throw ArgumentError(fmt::format("measure: rate_hz = {} must be >= 0 (0: keep the signal's times)",
                                    sensor.rate_hz));
  }
  if (sensor.noise_std.size() > 0) {
    out = add_gaussian_noise(out, sensor.noise_std, seed);
  }
  if (sensor.resolution.size() > 0) {
    out = quantise(out, sensor.resolution, sensor.quantiser);
  }
  out.validate("measure: output");
  return out;
}

}  // namespace hysim::experiments
