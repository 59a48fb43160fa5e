// Base inertial parameters by the energy-based grouping rules
// (mepam-model.md section 6, Appendices A-C), read from the KK table.
//
// Per serial chain, from the terminal link toward the base, on the parameters
// as already grouped by the links after it:
//  - a parameter whose energy function is identically constant has no effect;
//  - revolute joint j: YY_j, MZ_j, M_j are grouped into links j and j-1
//    (on the base: they have no effect);
//  - prismatic joint j: the inertia tensor of link j is grouped into link j-1;
//  - prismatic joint j with omega_j x z_j identically zero (proved
//    symbolically): MZ_j has no effect, MX_j, MY_j are grouped into link j-1
//    and the nearest revolute link's ZZ.
// Then (optionally) a numeric completion per chain, see grouping_options, and
// for a mechanism the remaining M of each leg's last link (its origin is the
// spherical-joint centre, a platform vertex) is grouped into the platform.
//
// The revolute and prismatic groupings are done as the transfer of a
// "pseudo body" (the grouped parameters, invariant under the joint motion)
// through the constant transform of the joint; for gamma_j = b_j = 0 this is
// exactly the spec's formulas, and it stays valid when gamma_j or b_j != 0.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/energy.hpp"

namespace pkmdyn::gen {

struct base_parameter {
  std::string name;                // "ZZR1_1", "MY1_1", "XXRP" (R when grouped into)
  int standard_index = -1;         // slot it takes in the standard order (0-based)
  GiNaC::ex expression;            // in the standard symbols, geometry numeric
  GiNaC::ex symbolic_expression;   // same, geometry as symbols (base_parameter_set::geometry)
  std::string expression_text;     // symbolic_expression printed, e.g. "ZZ1_1 + d2_1^2*M2_1"
  double value = 0.0;              // for the given inertial values
  std::string rule;                // "kept", or the rules that formed it: "revolute 2",
                                   // "prismatic 3", "parallel prismatic 3", "closed loop", "numeric"
};

// A geometry (or gravity) symbol and its numeric value.
struct geometry_value {
  GiNaC::symbol symbol;
  double value = 0.0;
};

struct base_parameter_set {
  std::vector<GiNaC::symbol> standard_symbols;  // standard order, named "XX1_1" .. "MP"
  std::vector<std::string> standard_names;
  std::vector<double> standard_values;          // the config's inertial values
  // Per standard index: "base", "no effect (...)" or "grouped (...)".
  std::vector<std::string> standard_fate;
  std::vector<base_parameter> parameters;       // body by body, [XX .. M] within a body
  std::vector<int> removed;                     // standard indices with no effect
  std::vector<int> grouped;                     // standard indices grouped into others
  std::vector<std::vector<double>> grouping;    // n_base x n_std, chi_b = K chi
  std::vector<GiNaC::symbol> base_symbols;      // one per base parameter, named as it
  std::vector<geometry_value> geometry;         // symbols of symbolic_expression
  std::vector<std::string> notes;               // rules left out or generalised, and why

  GiNaC::exmap geometry_map() const;            // symbol -> numeric value
  std::vector<double> base_values(const std::vector<double>& chi) const;      // K chi
  // Standard-length vector with chi_b in the base slots and 0 elsewhere (E chi_b):
  // the full model evaluated there is the base model.
  std::vector<double> placed(const std::vector<double>& chi_base) const;
  // Same, symbolically: standard symbol -> its base symbol, or 0.
  GiNaC::exmap placement_map() const;
};

// A serial chain fixed to the base, e.g. the RX-90 arm (mepam-model.md section 11).
struct serial_chain_input {
  std::vector<kk_row> rows;
  std::array<GiNaC::ex, 3> gravity{0, 0, 0};   // in the base frame
  std::vector<std::string> link_tags;           // name suffixes; default "1".."n"
  std::vector<geometry_value> geometry;         // values of the symbols in rows and gravity
  std::vector<std::array<double, 10>> inertia;  // optional standard values per link
};

struct grouping_options {
  // The rules are not complete for every geometry (e.g. a prismatic joint whose
  // axis is not parallel to omega but whose link turns about a fixed axis).
  // When set, what they leave dependent is grouped numerically (rule
  // "numeric"): per serial chain, the energy functions of the remaining
  // parameters are evaluated over random states and a column that is a linear
  // combination of earlier ones (modulo constants) is grouped into them.
  bool numeric_completion = true;
};

base_parameter_set base_parameters_serial(const serial_chain_input& chain, const grouping_options& options = {});

// The mechanism's base set: each leg by the serial rules, then the closed-loop
// grouping into the platform. Lengths become symbols (exact 0 when |x| <= 1e-15),
// angles exact Pi multiples when `exact`, else symbols. Throws input_error when
// the description is inconsistent (vertex count, bodies per leg).
base_parameter_set base_parameters_by_rules(const mechanism_description& mech,
                                            const grouping_options& options = {});

// Standard parameter names of a mechanism, in the standard order.
std::vector<std::string> standard_parameter_names(const mechanism_description& mech);

}  // namespace pkmdyn::gen
