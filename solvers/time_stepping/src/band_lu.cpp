#include "band_lu.hpp"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <limits>

namespace hysim::detail {

std::vector<int> reverse_cuthill_mckee(const std::vector<std::pair<int, int>>& pattern, int size) {
  std::vector<std::vector<int>> adjacent(static_cast<std::size_t>(size));
  for (const auto& [i, j] : pattern)
    if (i != j) {
      adjacent[static_cast<std::size_t>(i)].push_back(j);
      adjacent[static_cast<std::size_t>(j)].push_back(i);
    }
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  auto degree = [&](int v) { return adjacent[static_cast<std::size_t>(v)].size(); };
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(size));
  std::vector<char> placed(static_cast<std::size_t>(size), 0);
  std::vector<int> by_degree(static_cast<std::size_t>(size));
  for (int v = 0; v < size; ++v) by_degree[static_cast<std::size_t>(v)] = v;
  std::stable_sort(by_degree.begin(), by_degree.end(), [&](int a, int b) { return degree(a) < degree(b); });
  std::vector<int> next;
  for (int start : by_degree) {
    if (placed[static_cast<std::size_t>(start)]) continue;
    std::size_t head = order.size();
    order.push_back(start);
    placed[static_cast<std::size_t>(start)] = 1;
    while (head < order.size()) {
      const int v = order[head++];
      next.clear();
      for (int w : adjacent[static_cast<std::size_t>(v)])
        if (!placed[static_cast<std::size_t>(w)]) next.push_back(w), placed[static_cast<std::size_t>(w)] = 1;
      std::stable_sort(next.begin(), next.end(), [&](int a, int b) { return degree(a) < degree(b); });
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::reverse(order.begin(), order.end());
  return order;
}

BandSystem::BandSystem(const std::vector<std::pair<int, int>>& pattern, int size)
    : size_(size), perm_(reverse_cuthill_mckee(pattern, size)), pos_(static_cast<std::size_t>(size)) {
  for (int k = 0; k < size; ++k) pos_[static_cast<std::size_t>(perm_[static_cast<std::size_t>(k)])] = k;
  for (const auto& [i, j] : pattern) {
    const int d = pos_[static_cast<std::size_t>(i)] - pos_[static_cast<std::size_t>(j)];
    kl_ = std::max(kl_, d);
    ku_ = std::max(ku_, -d);
  }
  kv_ = kl_ + ku_;  // U's bandwidth after row interchanges
  ldab_ = 2 * kl_ + ku_ + 1;
  band_.setZero(ldab_, size);
  pivots_.assign(static_cast<std::size_t>(size), 0);
  work_.setZero(2 * size);
  inverse_diagonal_.setZero(size);
}

void BandSystem::set_zero() { band_.setZero(); }

bool BandSystem::factorize() {
  // dgbtf2: column j's pivot among rows j..j+kl; the interchange and the rank-1 update reach
  // column ju at most (ju grows by at most ku + pivot offset), all within the stored band.
  const int n = size_;
  int ju = 0;
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    const int km = std::min(kl_, n - 1 - j);
    int jp = 0;
    double best = std::abs(band_(kv_, j));
    for (int p = 1; p <= km; ++p)
      if (std::abs(band_(kv_ + p, j)) > best) best = std::abs(band_(kv_ + p, j)), jp = p;
    pivots_[static_cast<std::size_t>(j)] = j + jp;
    if (best == 0.0 || !std::isfinite(best)) {
      pivot_ratio_ = 0.0;
      return false;
    }
    largest = std::max(largest, best);
    smallest = std::min(smallest, best);
    ju = std::max(ju, std::min(j + ku_ + jp, n - 1));
    if (jp != 0)
      for (int c = j; c <= ju; ++c) std::swap(band_(kv_ + j - c, c), band_(kv_ + j + jp - c, c));
    if (km > 0) {
      const double inverse = 1.0 / band_(kv_, j);
      for (int r = 1; r <= km; ++r) band_(kv_ + r, j) *= inverse;
      for (int c = j + 1; c <= ju; ++c) {
        const double u = band_(kv_ + j - c, c);
        if (u == 0.0) continue;
        for (int r = 1; r <= km; ++r) band_(kv_ + j + r - c, c) -= band_(kv_ + r, j) * u;
      }
    }
  }
  // The substitution multiplies by reciprocals: a division on its critical path cost more than the rest.
  for (int j = 0; j < n; ++j) inverse_diagonal_[j] = 1.0 / band_(kv_, j);
  pivot_ratio_ = n > 0 ? smallest / largest : 1.0;
  return true;
}

// L (with the interchanges in the order they were made), then U, on `count` right-hand sides
// held in work_ one after another; raw column pointers, as these loops are the sparse step's hot spot.
void BandSystem::substitute(int count) {
  const int n = size_;
  const double* band = band_.data();
  for (int v = 0; v < count; ++v) {
    double* x = work_.data() + static_cast<std::ptrdiff_t>(v) * n;
    for (int j = 0; j + 1 < n; ++j) {
      const int p = pivots_[static_cast<std::size_t>(j)];
      if (p != j) std::swap(x[p], x[j]);
      const int lm = std::min(kl_, n - 1 - j);
      const double xj = x[j];
      const double* column = band + static_cast<std::ptrdiff_t>(j) * ldab_ + kv_;  // column[r] = L(j + r, j)
      for (int r = 1; r <= lm; ++r) x[j + r] -= column[r] * xj;
    }
    for (int j = n - 1; j >= 0; --j) {
      const double* column = band + static_cast<std::ptrdiff_t>(j) * ldab_ + kv_ - j;  // column[i] = U(i, j)
      const double xj = (x[j] *= inverse_diagonal_[j]);
      for (int i = std::max(0, j - kv_); i < j; ++i) x[i] -= column[i] * xj;
    }
  }
}

void BandSystem::solve(VectorRef b) {
  const int n = size_;
  for (int k = 0; k < n; ++k) work_[k] = b[perm_[static_cast<std::size_t>(k)]];
  substitute(1);
  for (int k = 0; k < n; ++k) b[perm_[static_cast<std::size_t>(k)]] = work_[k];
}

void BandSystem::solve(VectorRef b, VectorRef c) {
  const int n = size_;
  for (int k = 0; k < n; ++k) {
    const int i = perm_[static_cast<std::size_t>(k)];
    work_[k] = b[i], work_[n + k] = c[i];
  }
  substitute(2);
  for (int k = 0; k < n; ++k) {
    const int i = perm_[static_cast<std::size_t>(k)];
    b[i] = work_[k], c[i] = work_[n + k];
  }
}

}  // namespace hysim::detail
