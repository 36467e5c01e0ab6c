// Virtual sensors against closed forms: noise statistics within confidence limits, the
// quantisation error bound, sample-and-hold timing, difference quotients of a sine, and the
// Butterworth filter's gain and phase. And the seeded parameter perturbation.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "hysim/experiments/differentiation.hpp"
#include "hysim/experiments/parameter_perturbation.hpp"
#include "hysim/experiments/seeding.hpp"
#include "hysim/experiments/sensors.hpp"
#include "hysim/models/paper_rotor.hpp"

using namespace hysim;
using namespace hysim::experiments;
using std::numbers::pi;

namespace {

Signal sine(double frequency_hz, double step, double duration, double amplitude = 1.0) {
  const auto n = static_cast<Eigen::Index>(std::llround(duration / step)) + 1;
  Signal s{Vector(n), Matrix(1, n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    s.time[k] = static_cast<double>(k) * step;
    s.values(0, k) = amplitude * std::sin(2.0 * pi * frequency_hz * s.time[k]);
  }
  return s;
}

Signal zeros(Eigen::Index channels, Eigen::Index n) {
  return {Vector::LinSpaced(n, 0.0, static_cast<double>(n - 1) * 1e-3), Matrix::Zero(channels, n)};
}

}  // namespace

TEST_CASE("Gaussian noise has the stated standard deviation, within confidence limits, for every seed tried") {
  const Eigen::Index n = 20000;
  const double sigma = 0.5;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Signal noisy = add_gaussian_noise(zeros(1, n), Vector::Constant(1, sigma), seed);
    const Eigen::ArrayXd e = noisy.values.row(0).transpose().array();
    const double mean = e.mean();
    const double variance = (e - mean).square().sum() / static_cast<double>(n - 1);
    const double within_one_sigma = (e.abs() <= sigma).cast<double>().mean();
    INFO("seed " << seed);
    // 4-sigma limits of the estimators: mean ~ N(0, s^2/n), s^2/sigma^2 ~ N(1, 2/n), and the
    // fraction within one sigma ~ N(0.682689, p(1-p)/n).
    CHECK(std::abs(mean) < 4.0 * sigma / std::sqrt(static_cast<double>(n)));
    CHECK(std::abs(variance / (sigma * sigma) - 1.0) < 4.0 * std::sqrt(2.0 / static_cast<double>(n)));
    const double p = std::erf(1.0 / std::sqrt(2.0));
    CHECK(std::abs(within_one_sigma - p) < 4.0 * std::sqrt(p * (1 - p) / static_cast<double>(n)));
  }
}

TEST_CASE("Noise is reproducible per seed, differs between seeds, and a channel's does not depend on the others") {
  const Signal one = add_gaussian_noise(zeros(1, 100), Vector::Constant(1, 1.0), 42);
  const Signal again = add_gaussian_noise(zeros(1, 100), Vector::Constant(1, 1.0), 42);
  const Signal other = add_gaussian_noise(zeros(1, 100), Vector::Constant(1, 1.0), 43);
  const Signal three = add_gaussian_noise(zeros(3, 100), Vector::Constant(3, 1.0), 42);
  CHECK((one.values.array() == again.values.array()).all());
  CHECK((one.values.array() != other.values.array()).all());
  CHECK((three.values.row(0).array() == one.values.row(0).array()).all());
  // Channels are independent streams: sample correlation within 4 / sqrt(n).
  const Signal wide = add_gaussian_noise(zeros(2, 20000), Vector::Constant(2, 1.0), 7);
  const double correlation = wide.values.row(0).dot(wide.values.row(1)) / 20000.0;
  CHECK(std::abs(correlation) < 4.0 / std::sqrt(20000.0));
}

TEST_CASE("Quantisation: |error| <= resolution / 2 when rounding, 0 <= x - q < resolution when counting edges") {
  const double r = 1e-3;  // the rotor's encoders
  Signal ramp{Vector::LinSpaced(100001, 0.0, 1.0), Matrix(1, 100001)};
  ramp.values.row(0) = Eigen::RowVectorXd::LinSpaced(100001, -0.37, 0.41);
  const Signal rounded = quantise(ramp, Vector::Constant(1, r));
  const Signal counted = quantise(ramp, Vector::Constant(1, r), Quantiser::floor);
  const Eigen::ArrayXd e = (rounded.values - ramp.values).row(0).transpose().array();
  const Eigen::ArrayXd f = (ramp.values - counted.values).row(0).transpose().array();
  CHECK(e.abs().maxCoeff() <= r / 2 * (1 + 1e-9));
  CHECK(f.minCoeff() >= -1e-15);
  CHECK(f.maxCoeff() < r);
  // Every value is a whole number of counts.
  const Eigen::ArrayXd counts = rounded.values.row(0).transpose().array() / r;
  CHECK((counts - counts.round()).abs().maxCoeff() < 1e-9);
  // Over a fine ramp the rounding error is uniform on [-r/2, r/2]: RMS r / sqrt(12).
  CHECK(std::sqrt(e.square().mean()) == Approx(r / std::sqrt(12.0)).epsilon(0.01));
}

TEST_CASE("Sample-and-hold: samples at t0 + k / rate holding the latest value at or before") {
  // A unit step at t = 0.0123 on a 0.1 ms grid, sampled at 100 Hz.
  const Eigen::Index n = 1001;
  Signal step{Vector::LinSpaced(n, 0.0, 0.1), Matrix(1, n)};
  for (Eigen::Index k = 0; k < n; ++k) step.values(0, k) = step.time[k] >= 0.0123 ? 1.0 : 0.0;
  const Signal held = sample_and_hold(step, 100.0);
  REQUIRE(held.samples() == 11);
  for (Eigen::Index k = 0; k < held.samples(); ++k) {
    CHECK(held.time[k] == Approx(0.01 * static_cast<double>(k)).margin(1e-15));
    CHECK(held.values(0, k) == (k >= 2 ? 1.0 : 0.0));  // the step at 12.3 ms is first seen at 20 ms
  }
  // A ramp on a grid offset by half a fine step: the held value lags t_k by that half step.
  Signal ramp{Vector::LinSpaced(1000, 5e-5, 5e-5 + 999e-4), Matrix(1, 1000)};
  ramp.values.row(0) = ramp.time.transpose();
  const Signal ramp_held = sample_and_hold(ramp, 100.0, 0.01);
  for (Eigen::Index k = 0; k < ramp_held.samples(); ++k) {
    CHECK(ramp_held.values(0, k) == Approx(ramp_held.time[k] - 5e-5).margin(1e-12));
  }
  CHECK_THROWS_WITH(sample_and_hold(step, 0.0), Catch::Contains("rate_hz"));
  CHECK_THROWS_WITH(sample_and_hold(step, 100.0, 0.5), Catch::Contains("outside"));
}

TEST_CASE("Difference quotients of a sine equal their closed forms") {
  const double f = 5.0, h = 1e-3, w = 2 * pi * f;
  const Signal x = sine(f, h, 1.0);
  const Signal central = differentiate(x, Difference::central);
  const Signal backward = differentiate(x, Difference::backward);
  for (Eigen::Index k = 1; k + 1 < x.samples(); ++k) {
    const double t = x.time[k];
    CHECK(central.values(0, k) == Approx(std::sin(w * h) / h * std::cos(w * t)).margin(1e-9));
    CHECK(backward.values(0, k) == Approx(2 * std::sin(w * h / 2) / h * std::cos(w * (t - h / 2))).margin(1e-9));
  }
}

TEST_CASE("The Butterworth low-pass has gain 1 at DC, 1/sqrt(2) at the cut-off, and the analog prototype's response") {
  const double h = 1e-3, fc = 20.0;
  const ButterworthLowPass filter(fc, h);
  CHECK(std::abs(filter.response(0.0)) == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(filter.response(fc)) == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-12));
  const double wc = 2 / h * std::tan(pi * fc * h);
  for (const double f : {1.0, 7.0, 20.0, 55.0, 200.0}) {
    const double warped = 2 / h * std::tan(pi * f * h);
    const std::complex<double> s(0.0, warped);
    const std::complex<double> analog = wc * wc / (s * s + std::sqrt(2.0) * wc * s + wc * wc);
    CHECK(std::abs(filter.response(f) - analog) < 1e-12);
  }
  CHECK_THROWS_WITH(ButterworthLowPass(600.0, h), Catch::Contains("Nyquist"));
}

TEST_CASE("A filtered sine settles to gain |H| and phase arg H, forward-backward gives |H|^2 and no phase") {
  const double h = 1e-3, fc = 20.0, f = 12.0, w = 2 * pi * f;
  const ButterworthLowPass filter(fc, h);
  const std::complex<double> H = filter.response(f);
  const Signal x = sine(f, h, 4.0);
  const Signal causal = filter.apply(x, false);
  const Signal zero_phase = filter.apply(x, true);
  const Eigen::Index n = x.samples();
  for (Eigen::Index k = n / 4; k < 3 * n / 4; k += 7) {  // away from both ends' transients
    const double t = x.time[k];
    CHECK(causal.values(0, k) == Approx(std::abs(H) * std::sin(w * t + std::arg(H))).margin(1e-6));
    CHECK(zero_phase.values(0, k) == Approx(std::norm(H) * std::sin(w * t)).margin(1e-6));
  }
}

TEST_CASE("Velocities from positions: (sin(w h) / h) |H|^2 cos(w t) for a sine, as the paper's comparison signal") {
  const double h = 1e-3, fc = 20.0, f = 3.0, w = 2 * pi * f;
  const Signal x = sine(f, h, 4.0, 0.7);
  const Signal v = velocity_from_positions(x, fc);
  const double gain = std::sin(w * h) / h * std::norm(ButterworthLowPass(fc, h).response(f));
  for (Eigen::Index k = x.samples() / 4; k < 3 * x.samples() / 4; k += 11) {
    CHECK(v.values(0, k) == Approx(0.7 * gain * std::cos(w * x.time[k])).margin(1e-6));
  }
  Signal uneven = x;
  uneven.time[10] += 2e-4;
  CHECK_THROWS_WITH(velocity_from_positions(uneven, fc), Catch::Contains("not uniformly sampled"));
}

TEST_CASE("Parameter perturbation: within the stated bounds, seeded, stable per name") {
  using P = models::RotorParameters;
  const P nominal;
  const std::vector<ParameterBound<P>> bounds{{"J_l", &P::J_l, 5.0}, {"T_sl", &P::T_sl, 10.0}};
  PerturbationReport report;
  const P plant = perturb(nominal, bounds, 11, Deviation::uniform, &report);
  REQUIRE(report.parameters.size() == 2);
  CHECK(std::abs(report.parameters[0].deviation_percent) <= 5.0);
  CHECK(std::abs(report.parameters[1].deviation_percent) <= 10.0);
  CHECK(plant.J_l == Approx(nominal.J_l * (1 + report.parameters[0].deviation_percent / 100)).epsilon(1e-15));
  CHECK(plant.T_sl == Approx(nominal.T_sl * (1 + report.parameters[1].deviation_percent / 100)).epsilon(1e-15));
  CHECK(plant.k_m == nominal.k_m);  // untouched
  CHECK_THAT(report.text(), Catch::Contains("J_l: ") && Catch::Contains("(bound 5 %)"));

  // The same seed, the same plant; J_l's draw unchanged when T_sl is dropped from the list.
  CHECK(perturb(nominal, bounds, 11, Deviation::uniform).J_l == plant.J_l);
  CHECK(perturb(nominal, {{"J_l", &P::J_l, 5.0}}, 11, Deviation::uniform).J_l == plant.J_l);

  // extreme: exactly +-percent; over many seeds both signs occur.
  int positive = 0;
  for (std::uint64_t seed = 0; seed < 64; ++seed) {
    const double d = draw_deviation_percent(seed, "k_theta", 3.0, Deviation::extreme);
    CHECK(std::abs(d) == 3.0);
    positive += d > 0;
  }
  CHECK(positive > 16);
  CHECK(positive < 48);

  CHECK_THROWS_WITH(perturb(nominal, {{"J_l", &P::J_l, 5.0}, {"J_l", &P::J_l, 1.0}}, 1, Deviation::uniform),
                    Catch::Contains("'J_l' is listed twice"));
  CHECK_THROWS_WITH(perturb(nominal, {{"J_l", &P::J_l, 100.0}}, 1, Deviation::uniform), Catch::Contains("'J_l'"));
}

TEST_CASE("A matrix parameter is scaled as a whole") {
  struct Plant {
    Matrix K;
  };
  const Plant nominal{Matrix::Identity(2, 2) * 4.0};
  PerturbationReport report;
  const Plant p = perturb(nominal, {{"K", &Plant::K, 2.0}}, 5, Deviation::extreme, &report);
  CHECK(((p.K - nominal.K * (1 + report.parameters[0].deviation_percent / 100)).array().abs() < 1e-15).all());
  CHECK(std::abs(report.parameters[0].deviation_percent) == 2.0);
}

TEST_CASE("Point seeds are distinct for distinct points and sweeps") {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < 4; ++s)
    for (std::size_t i = 0; i < 256; ++i) seeds.push_back(point_seed(s, i));
  std::sort(seeds.begin(), seeds.end());
  CHECK(std::adjacent_find(seeds.begin(), seeds.end()) == seeds.end());
}

TEST_CASE("measure() is sample-and-hold, then noise, then quantisation, in that order") {
  const Signal truth = sine(2.0, 1e-4, 0.5, 0.3);
  const SensorModel encoder{.rate_hz = 1000.0, .noise_std = Vector::Constant(1, 2e-4),
                            .resolution = Vector::Constant(1, 1e-3), .quantiser = Quantiser::floor};
  const Signal y = measure(truth, encoder, 99);
  const Signal by_hand =
      quantise(add_gaussian_noise(sample_and_hold(truth, 1000.0), encoder.noise_std, 99), encoder.resolution,
               Quantiser::floor);
  REQUIRE(y.samples() == 501);
  CHECK((y.time.array() == by_hand.time.array()).all());
  CHECK((y.values.array() == by_hand.values.array()).all());
  CHECK_THROWS_WITH(measure(truth, {.rate_hz = -1.0, .noise_std = {}, .resolution = {}, .quantiser = Quantiser::round}, 1),
                    Catch::Contains("rate_hz"));
}
