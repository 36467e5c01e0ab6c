#pragma once
// Sensor models applied to a simulated signal, each deterministic for a given seed.
//
//   Signal truth = ...;                                      // dense plant output
//   Signal held  = sample_and_hold(truth, 1000.0);           // a 1 kHz sensor
//   Signal noisy = add_gaussian_noise(held, Vector::Constant(1, 1e-6), seed);
//   Signal enc   = quantise(held, Vector::Constant(1, 1e-3)); // an encoder resolving 1e-3 rad
//   // or all three, in the order a sampled ADC / encoder applies them:
//   Signal y = measure(truth, {.rate_hz = 1000, .noise_std = s, .resolution = r}, seed);
#include <cstdint>

#include "hysim/experiments/signal.hpp"

namespace hysim::experiments {

/// x + std_dev[i] * N(0, 1) on channel i; channel i's stream is stream_seed(seed, "channel i"),
/// so a channel's noise does not depend on how many other channels there are. std_dev has one
/// entry per channel, each >= 0 and finite.
Signal add_gaussian_noise(const Signal& signal, const Vector& std_dev, std::uint64_t seed);

/// How quantise() takes a value to a multiple of the resolution.
enum class Quantiser {
  round,  ///< nearest multiple of the resolution: |error| <= resolution / 2 (an ADC)
  floor,  ///< the multiple at or below: 0 <= x - q < resolution (a counter of encoder edges)
};

/// Each channel i to multiples of resolution[i] (> 0, finite).
Signal quantise(const Signal& signal, const Vector& resolution, Quantiser mode = Quantiser::round);

/// A sensor sampling at rate_hz from t_start (default: the signal's first time): the samples at
/// t_k = t_start + k / rate_hz <= the last time, each holding the latest value of `signal` at or
/// before t_k (to within 1e-9 of a period, against rounding of t_k). Feed it a dense signal.
Signal sample_and_hold(const Signal& signal, double rate_hz);
/// The same from `t_start`, which must lie within the signal's times.
Signal sample_and_hold(const Signal& signal, double rate_hz, double t_start);

/// A sensor: sample-and-hold (rate_hz > 0; 0 keeps the signal's times), then additive noise
/// (noise_std empty = none), then quantisation (resolution empty = none).
struct SensorModel {
  double rate_hz = 0.0;    ///< sampling rate [Hz] of the sample-and-hold; 0: keep the signal's times
  Vector noise_std;        ///< standard deviation of the additive Gaussian noise, one per channel (empty: no noise)
  Vector resolution;       ///< quantisation step, one per channel (empty: no quantisation)
  Quantiser quantiser = Quantiser::round;  ///< how values go to multiples of the resolution
};
/// `truth` through `sensor`, the noise drawn from `seed`; ArgumentError for a negative or non-finite rate_hz.
Signal measure(const Signal& truth, const SensorModel& sensor, std::uint64_t seed);

}  // namespace hysim::experiments
