// hysim monotonicity <law> [--m M]: the most negative slope of a friction law, and whether the
// loop transformation rho(v) - m v is monotone (by default with m the slope found).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "command_registry.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace hysim::cli {

using namespace runs;  // the runs the CLI shares with the Python module
namespace {

std::shared_ptr<const ScalarSetValuedMap> friction_law(const std::string& name) {
  if (name == "doris2008") return std::make_shared<const StribeckFriction>(models::paper_rotor().friction());
  if (name == "belt") return std::make_shared<const models::DecreasingCoulombFriction>(1.0, 3.0);
  return nullptr;
}

void add_monotonicity_command(CLI::App& root) {
  static std::string law;
  static std::optional<double> m;
  static bool json = false;
  auto* cmd = root.add_subcommand("monotonicity", "Most negative slope of a friction law and its loop transformation");
  cmd->add_option("law", law, "doris2008 (law 18, Table I of Doris et al. 2008) or belt (F_s = 1, delta = 3)")->required();
  cmd->add_option_function<std::string>(
         "--m", [](const std::string& text) { m = parse_real("--m", text); },
         "Slope m of the loop transformation rho(v) - m v (default: the one computed)")
      ->type_name("M");
  cmd->add_flag("--json", json, "Print one JSON object on stdout");
  cmd->callback([] {
    const auto rho = friction_law(law);
    if (!rho) throw ArgumentError(fmt::format("unknown law '{}' (laws: doris2008, belt)", law));
    const MonotonicityReport original = check_monotonicity(*rho);
    const double m_used =
        m ? *m : (original.monotone ? 0.0 : original.most_negative_slope - 1e-6 * std::max(1.0, std::abs(original.most_negative_slope)));
    const MonotonicityReport transformed = check_monotonicity(LoopTransformedMap(rho, m_used));
    if (json) {
      const nlohmann::json out = {{"law", rho->describe()},
                                  {"monotone", original.monotone},
                                  {"most_negative_slope", original.most_negative_slope},
                                  {"at", original.at},
                                  {"m", m_used},
                                  {"transformed_monotone", transformed.monotone},
                                  {"transformed_most_negative_slope", transformed.most_negative_slope}};
      fmt::print("{}\n", out.dump(2));
    } else {
      fmt::print("{}\nwith m = {:.9g}: {}\n", original.message, m_used, transformed.message);
    }
    exit_code() = exit_ok;
  });
}

const CommandRegistration monotonicity_registration{25, &add_monotonicity_command};

}  // namespace
}  // namespace hysim::cli
