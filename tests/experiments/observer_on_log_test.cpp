// An observer with an online step(y, u), run over a log: the trace holds xhat_k and its error
// against the log's validation signal, here for a scalar Luenberger observer whose error obeys
// e_k = (a - l)^k e_0 exactly. And holding a non-uniform log on the observer's fixed-rate grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "hysim/experiments/observer_on_log.hpp"
#include "hysim/experiments/sensors.hpp"

using namespace hysim;
using namespace hysim::experiments;

namespace {

// x_{k+1} = a x_k + b u_k, y = x, logged with the state itself as the validation signal.
ExperimentLog scalar_plant_log(double a, double b, double x0, Eigen::Index n) {
  ExperimentLog log;
  log.columns = {.time = "t", .inputs = {"u"}, .outputs = {"y"}, .validation = {"x"}};
  log.time = Vector::LinSpaced(n, 0.0, 0.01 * static_cast<double>(n - 1));
  log.inputs.resize(1, n);
  log.outputs.resize(1, n);
  log.validation.resize(1, n);
  double x = x0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = std::sin(0.3 * static_cast<double>(k));
    log.inputs(0, k) = u;
    log.outputs(0, k) = x;
    log.validation(0, k) = x;
    x = a * x + b * u;
  }
  return log;
}

}  // namespace

TEST_CASE("A Luenberger observer on a logged plant: the trace's error is (a - l)^k e0") {
  const double a = 0.95, b = 0.2, l = 0.6, x0 = 1.0, xhat0 = -2.0;
  const ExperimentLog log = scalar_plant_log(a, b, x0, 40);
  Vector xhat = Vector::Constant(1, xhat0);
  const EstimateTrace trace = run_observer_on_log(
      log, [&](ConstVectorRef y, ConstVectorRef u) { xhat = a * xhat + b * u + l * (y - xhat); },
      [&]() -> const Vector& { return xhat; }, [](const Vector& x) -> Vector { return 1.0 * x; });
  REQUIRE(trace.estimates.cols() == 40);
  for (Eigen::Index k = 0; k < 40; ++k) {
    CHECK(trace.validation_error(0, k) == Approx(std::pow(a - l, static_cast<double>(k)) * (xhat0 - x0)).margin(1e-14));
  }
  const CsvTable csv = parse_csv(format_estimates(trace, {"xhat"}, {"x"}));
  CHECK(csv.records[0].fields == std::vector<std::string>{"t", "xhat", "e_x"});
  CHECK(std::stod(csv.records[1].fields[2]) == xhat0 - x0);
  CHECK_THROWS_WITH(format_estimates(trace, {"a", "b"}, {"x"}), Catch::Contains("2 state and 1 validation names"));
}

TEST_CASE("Holding a non-uniform log on a uniform grid takes the latest sample at or before each grid time") {
  ExperimentLog log;
  log.columns = {.time = "t", .inputs = {}, .outputs = {"y"}, .validation = {}};
  log.time = (Vector(6) << 0.0, 0.009, 0.021, 0.03, 0.031, 0.07).finished();
  log.inputs.resize(0, 6);
  log.outputs = (Matrix(1, 6) << 0, 1, 2, 3, 4, 5).finished();
  log.validation.resize(0, 6);
  log.lines = {2, 3, 4, 5, 6, 7};
  HoldReport report;
  const ExperimentLog grid = hold_on_uniform_grid(log, 0.01, &report);
  // grid 0, .01, ..., .07: holds samples 0, 1, 1, 3 (not 4: t = .031 > .03), 4, 4, 4, 5.
  REQUIRE(grid.samples() == 8);
  const std::vector<double> expected{0, 1, 1, 3, 4, 4, 4, 5};
  for (Eigen::Index k = 0; k < 8; ++k) {
    CHECK(grid.time[k] == Approx(0.01 * static_cast<double>(k)).margin(1e-15));
    CHECK(grid.outputs(0, k) == expected[static_cast<std::size_t>(k)]);
  }
  CHECK(grid.lines == std::vector<std::size_t>{2, 3, 3, 5, 6, 6, 6, 7});
  CHECK(report.repeated == 3);
  CHECK(report.skipped == 1);  // sample 2 (t = .021) is overtaken by sample 3 before t = .03
  CHECK_THROWS_WITH(hold_on_uniform_grid(log, 0.0), Catch::Contains("h = 0"));
}

TEST_CASE("A virtual experiment's log: measured signals on one sensor grid, written and read back exactly") {
  const Eigen::Index n = 2001;
  Signal truth{Vector::LinSpaced(n, 0.0, 0.2), Matrix(2, n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    truth.values(0, k) = std::sin(30.0 * truth.time[k]);
    truth.values(1, k) = std::cos(30.0 * truth.time[k]);
  }
  const Signal held = sample_and_hold(truth, 1000.0);
  const Signal y = measure(truth.channel(0), {.rate_hz = 1000.0, .noise_std = Vector::Constant(1, 1e-3),
                                              .resolution = {}, .quantiser = Quantiser::round}, 3);
  const Signal u{held.time, Matrix::Ones(1, held.samples())};
  const LogColumns columns{.time = "t", .inputs = {"u"}, .outputs = {"y1"}, .validation = {"y2"}};
  const ExperimentLog log = log_from_signals(columns, u, y, held.channel(1));
  const auto path = std::filesystem::temp_directory_path() / "hysim_virtual_log.csv";
  write_experiment_log(path, log);
  const ExperimentLog back = read_experiment_log(path, {.columns = columns, .options = {}});
  CHECK(back.samples() == 201);
  CHECK(back.summary.uniform());
  CHECK((back.outputs.array() == log.outputs.array()).all());
  CHECK((back.validation.array() == held.values.row(1).array()).all());
  std::filesystem::remove(path);

  const Signal coarse = sample_and_hold(truth.channel(1), 500.0);
  CHECK_THROWS_WITH(log_from_signals(columns, u, y, coarse), Catch::Contains("validation is not on the outputs' times"));
  CHECK_THROWS_WITH(log_from_signals(columns, u, held, held.channel(1)), Catch::Contains("outputs has 2 channels"));
}
