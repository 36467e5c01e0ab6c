// The band LU of the sparse Moreau path (solvers/time_stepping/src/band_lu.hpp, internal) against
// Eigen's dense LU: random sparse patterns in scrambled order (so that the reordering matters),
// zero diagonals (so that pivoting matters), one and two right-hand sides, refactorization of
// new values on the same pattern.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <random>

#include "../../solvers/time_stepping/src/band_lu.hpp"

using namespace hysim;
using hysim::detail::BandSystem;

namespace {

// A chain-like banded matrix in a random symmetric permutation, with some diagonal entries zero.
std::vector<std::pair<int, int>> scrambled_band_pattern(int n, int width, std::mt19937& rng) {
  std::vector<int> relabel(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) relabel[static_cast<std::size_t>(i)] = i;
  std::shuffle(relabel.begin(), relabel.end(), rng);
  std::vector<std::pair<int, int>> pattern;
  std::bernoulli_distribution keep(0.6);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - width); j <= std::min(n - 1, i + width); ++j)
      if (i == j || keep(rng)) pattern.emplace_back(relabel[static_cast<std::size_t>(i)], relabel[static_cast<std::size_t>(j)]);
  return pattern;
}

}  // namespace

TEST_CASE("Band LU solves scrambled sparse systems as dense LU does", "[sparse][band]") {
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal;
  std::bernoulli_distribution zero_diagonal(0.3);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + trial * 3, width = 1 + trial % 4;
    INFO("n = " << n << ", width " << width);
    const auto pattern = scrambled_band_pattern(n, width, rng);
    BandSystem band(pattern, n);
    REQUIRE(band.lower_bandwidth() <= 4 * width);  // the reordering recovers a narrow band
    REQUIRE(band.upper_bandwidth() <= 4 * width);
    for (int refactorization = 0; refactorization < 3; ++refactorization) {
      Matrix dense = Matrix::Zero(n, n);
      band.set_zero();
      for (const auto& [i, j] : pattern) {
        const double value = (i == j && zero_diagonal(rng)) ? 0.0 : normal(rng);
        dense(i, j) += value;
        band.add(i, j, value);
      }
      Eigen::FullPivLU<Matrix> reference(dense);
      if (!reference.isInvertible() || reference.rcond() < 1e-10) continue;
      REQUIRE(band.factorize());
      Vector b = Vector::NullaryExpr(n, [&] { return normal(rng); }), c = Vector::NullaryExpr(n, [&] { return normal(rng); });
      const Vector xb = reference.solve(b), xc = reference.solve(c);
      Vector one = b;
      band.solve(one);
      REQUIRE((one - xb).norm() <= 1e-9 * (1.0 + xb.norm()));
      band.solve(b, c);
      REQUIRE((b - xb).norm() <= 1e-9 * (1.0 + xb.norm()));
      REQUIRE((c - xc).norm() <= 1e-9 * (1.0 + xc.norm()));
    }
  }
}

TEST_CASE("Band LU reports an exactly singular matrix", "[sparse][band]") {
  BandSystem band({{0, 0}, {0, 1}, {1, 0}, {1, 1}}, 2);
  band.add(0, 0, 1.0), band.add(0, 1, 2.0), band.add(1, 0, 2.0), band.add(1, 1, 4.0);
  REQUIRE_FALSE(band.factorize());
  band.set_zero();
  band.add(0, 0, 1.0), band.add(1, 1, 1e-20);
  REQUIRE(band.factorize());
  REQUIRE(band.pivot_ratio() < 1e-14);
}
