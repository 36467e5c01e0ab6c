#include "hysim/runs/catalogue_report.hpp"

#include "hysim/models/catalogue.hpp"

namespace hysim::runs {
namespace {

using nlohmann::json;

json entry_json(const std::string& name, const char* kind, const std::string& description, json solvers,
                const std::vector<models::ModelParameter>& parameters, const std::vector<models::StateVariable>& states,
                const Vector& x0, double t_end) {
  json p = json::array(), s = json::array(), x = json::array();
  for (const auto& q : parameters) p.push_back({{"name", q.name}, {"default", q.default_value}, {"unit", q.unit}, {"description", q.description}});
  for (const auto& v : states) s.push_back({{"name", v.name}, {"unit", v.unit}});
  for (Eigen::Index k = 0; k < x0.size(); ++k) x.push_back(x0[k]);
  return {{"name", name}, {"kind", kind}, {"description", description}, {"solvers", std::move(solvers)},
          {"parameters", std::move(p)}, {"states", std::move(s)}, {"x0", std::move(x)}, {"t_end", t_end}};
}

}  // namespace

json catalogue_json() {
  json out = json::array();
  for (const auto& m : models::hybrid_models())
    out.push_back(entry_json(m.name, "hybrid automaton", m.description, {"event"}, m.parameters, m.states, m.initial_state, m.default_t_end));
  for (const auto& m : models::inclusion_models()) {
    const models::InclusionModel model = m.model(m.defaults());
    out.push_back(entry_json(m.name, "differential inclusion", m.description, {"event", "moreau"}, m.parameters, m.states, model.x0, model.t_end));
  }
  for (const auto& m : models::mechanical_models()) {
    const models::MechanicalModel model = m.model(m.defaults());
    const json solvers = model.moreau_jean_only().empty() ? json{"event", "moreau-jean", "hybrid"} : json{"moreau-jean"};
    out.push_back(entry_json(m.name, "mechanical model", m.description, solvers, m.parameters, model.states, model.x0(), model.t_end));
  }
  for (const auto& m : models::complementarity_models()) {
    const models::ComplementarityModel model = m.model(m.defaults());
    out.push_back(entry_json(m.name, "complementarity system", m.description, {"moreau"}, m.parameters, model.states, model.x0, model.t_end));
  }
  return out;
}

}  // namespace hysim::runs
