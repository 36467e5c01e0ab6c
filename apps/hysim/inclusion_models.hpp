#pragma once
// The differential inclusions `hysim simulate` knows by name, and how it runs them:
//   --solver moreau : Moreau time-stepping (after a loop transformation if the map is not monotone)
//   --solver event  : the stick/slip hybrid automaton of the same inclusion, on CVODE
// Both print the same JSON: the run summary, `events`, `phases` ({kind: "stick"|"slip", t_start,
// t_end}) and `steps`.
#include <functional>
#include <string>
#include <vector>

#include "hysim/models/inclusion_model.hpp"

namespace hysim::cli {

struct InclusionModelEntry {
  std::string name;
  std::string description;
  std::function<models::InclusionModel()> build;
};

const std::vector<InclusionModelEntry>& inclusion_models();
/// nullptr if no inclusion model has this name.
const InclusionModelEntry* find_inclusion_model(const std::string& name);
/// "a, b": for error messages and help texts.
std::string inclusion_model_names();

struct InclusionRunArguments {
  std::string solver = "moreau";  ///< "moreau" or "event"
  double t_end = -1.0;            ///< < 0: the model's default
  double h = 1e-3;                ///< Moreau step
  double theta = 1.0;             ///< Moreau theta
  double rtol = 1e-8;             ///< event-driven tolerances
  double atol = 1e-10;
  std::string method = "bdf";     ///< event-driven: "bdf" or "adams"
  double output_interval = 0.0;   ///< Moreau: record every round(interval / h) steps (0: every step)
  std::string samples_csv;
  std::string events_csv;
  bool json = false;
};

/// Runs the model, prints JSON on stdout (or a report on stderr) and sets exit_code().
void run_inclusion_simulation(const InclusionRunArguments& arguments, const InclusionModelEntry& entry);

}  // namespace hysim::cli
