// api::mechanism: a loaded config and what its derivations share, computed once.
#include <mutex>

#include "pkmdyn/api.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"

namespace pkmdyn::api {

struct mechanism::shared {
  mechanism_description d;
  std::once_flag ref_once, base_once;
  gen::reference_values ref;
  std::optional<gen::base_parameter_set> set;
  gen::base_placement placement;
  std::string base_error;  // why the grouping rules do not apply, when they do not
};

mechanism mechanism::load(const std::string& path) { return mechanism(gen::load_mechanism(path)); }

mechanism::mechanism(mechanism_description d) : s_(std::make_shared<shared>()) { s_->d = std::move(d); }

const mechanism_description& mechanism::description() const { return s_->d; }
const std::string& mechanism::name() const { return s_->d.name; }
std::string mechanism::identifier() const { return gen::mechanism_identifier(s_->d); }

const gen::reference_values& mechanism::reference() const {
  std::call_once(s_->ref_once, [this] { s_->ref = gen::compute_reference_values(s_->d); });
  return s_->ref;
}

const gen::base_placement& mechanism::base_placement() const {
  std::call_once(s_->base_once, [this] {
    try {
      s_->set = gen::base_parameters_by_rules(s_->d);
      s_->placement = gen::placement_of(*s_->set);
    } catch (const std::exception& e) {
      s_->base_error = e.what();
    }
  });
  if (!s_->set) throw input_error(s_->d.source + ": no base parameters: " + s_->base_error);
  return s_->placement;
}

std::vector<base_parameter> mechanism::base_parameters() const {
  base_placement();
  std::vector<base_parameter> r;
  for (const auto& p : s_->set->parameters) r.push_back({p.name, p.expression_text, p.rule, p.value});
  return r;
}

trajectory_description load_trajectory(const std::string& path) { return gen::load_trajectory(path); }

trajectory_description motion(const std::string& trajectory_file, const std::string& paper, int samples) {
  if (trajectory_file.empty() == paper.empty())
    throw input_error("give exactly one of --trajectory FILE and --paper A|B");
  trajectory_description tr;
  if (!paper.empty()) {
    if (paper != "A" && paper != "B") throw input_error("--paper: expected A or B, got '" + paper + "'");
    tr = paper_trajectory(paper[0]);
  } else {
    tr = gen::load_trajectory(trajectory_file);
  }
  if (samples != 0) {
    if (samples < 2) throw input_error("--samples: at least 2, got " + std::to_string(samples));
    tr.samples = samples;
  }
  return tr;
}

}  // namespace pkmdyn::api
