#include "hysim/core/complementarity/linear_complementarity_system.hpp"

#include <fmt/format.h>

#include <set>

#include "hysim/core/errors.hpp"

namespace hysim {

int LinearComplementaritySystem::input_dim() const { return static_cast<int>(std::max(E.cols(), F.cols())); }

void LinearComplementaritySystem::validate() const {
  std::vector<std::string> problems;
  const Eigen::Index n = A.rows(), k = D.rows();
  const auto shape = [&](const char* name, const Matrix& m, Eigen::Index rows, Eigen::Index cols, bool optional) {
    if (optional && m.size() == 0) return;
    if (m.rows() != rows || m.cols() != cols)
      problems.push_back(fmt::format("{} is {} x {}, expected {} x {}", name, m.rows(), m.cols(), rows, cols));
    else if (!m.allFinite())
      problems.push_back(fmt::format("{} has a non-finite entry", name));
  };
  if (n == 0) problems.emplace_back("A is empty: the state needs at least one entry");
  if (k == 0) problems.emplace_back("D is empty: there is no complementarity pair (write the system as an ODE)");
  shape("A", A, n, n, false);
  shape("D", D, k, k, false);
  shape("B", B, n, k, false);
  shape("C", C, k, n, false);
  const Eigen::Index m = std::max(E.cols(), F.cols());
  shape("E", E, n, m, true);
  shape("F", F, k, m, true);
  if (E.size() && F.size() && E.cols() != F.cols())
    problems.push_back(fmt::format("E has {} input columns and F {}: they must agree", E.cols(), F.cols()));
  if (e0.size() && e0.size() != n) problems.push_back(fmt::format("e0 has {} entries, expected {}", e0.size(), n));
  else if (!e0.allFinite()) problems.emplace_back("e0 has a non-finite entry");
  if (f0.size() && f0.size() != k) problems.push_back(fmt::format("f0 has {} entries, expected {}", f0.size(), k));
  else if (!f0.allFinite()) problems.emplace_back("f0 has a non-finite entry");
  if (!pairs.empty()) {
    if (static_cast<Eigen::Index>(pairs.size()) != k)
      problems.push_back(fmt::format("{} pair names for {} pairs", pairs.size(), k));
    std::set<std::string> seen;
    for (const ComplementarityPair& p : pairs) {
      if (p.name.empty()) problems.emplace_back("a pair has an empty name");
      else if (!seen.insert(p.name).second) problems.push_back(fmt::format("the pair name '{}' is used twice", p.name));
      else if (p.name.find_first_of("+:") != std::string::npos)
        problems.push_back(fmt::format("the pair name '{}' contains '+' or ':', which mode and event names use", p.name));
    }
  }
  if (problems.empty()) return;
  std::string message = "LinearComplementaritySystem:";
  for (const std::string& p : problems) message += (problems.size() == 1 ? " " : "\n  ") + p;
  throw ModelError(message);
}

std::string LinearComplementaritySystem::pair_name(int i) const {
  return pairs.empty() ? fmt::format("p{}", i) : pairs.at(static_cast<std::size_t>(i)).name;
}

bool LinearComplementaritySystem::pair_on(int i, double lambda) const {
  const bool positive_means_on = pairs.empty() || pairs[static_cast<std::size_t>(i)].on_when_multiplier_positive;
  return positive_means_on ? lambda > 0.0 : !(lambda > 0.0);
}

void LinearComplementaritySystem::append_mode_name(const std::vector<char>& on, std::string& name) const {
  name.clear();
  for (std::size_t i = 0; i < on.size(); ++i) {
    if (!on[i]) continue;
    if (!name.empty()) name += '+';
    name += pairs.empty() ? fmt::format("p{}", i) : pairs[i].name;
  }
  if (name.empty()) name = "off";
}

std::string LinearComplementaritySystem::switch_label(int i, bool to_on) const {
  return fmt::format("{}:{}", pair_name(i), to_on ? "off->on" : "on->off");
}

}  // namespace hysim
