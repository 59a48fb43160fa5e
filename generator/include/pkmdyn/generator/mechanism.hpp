// Loading a mechanism description from the YAML format of interfaces.md
// section 1, with every check the format promises.
#pragma once

#include <string>

#include "pkmdyn/description.hpp"

namespace pkmdyn::gen {

// Reads and checks the file. Throws pkmdyn::input_error with
// "<file>:<line>: <key path>: <reason>" (key paths like legs[0].joints[2].alpha,
// indices 0-based; line 0 when there is no line, e.g. file not found).
// `leg_types::any` skips the check that every leg is of a type the library
// derives (general-legs.md section 2): only the independent reference, which
// solves any leg numerically, reads configs that way.
enum class leg_types { known_only, any };
pkmdyn::mechanism_description load_mechanism(const std::string& path, leg_types legs = leg_types::known_only);

// Same from YAML text; `source_name` is what messages and description.source name.
pkmdyn::mechanism_description parse_mechanism(const std::string& yaml_text, const std::string& source_name,
                                              leg_types legs = leg_types::known_only);

// The C++ identifier the generated code uses for a mechanism named `name`:
// lowercase ASCII letters and digits, every other run of characters one
// underscore (none at the ends), "m_" before a leading digit, "_m" after a
// keyword. Empty when the name has no letter or digit (the loader refuses it).
std::string cpp_identifier(const std::string& name);

// Reads a whole file; throws input_error "<path>: cannot read file: <reason>".
// Shared with the trajectory loader.
std::string read_text_file(const std::string& path);

// Checks the inertial parameters of one body (mass positive, tensor about the
// centre of mass symmetric, positive semi-definite, triangle inequality, all to
// a relative tolerance of 1e-9). Returns an empty string when they pass, else
// the reason. Exposed for tests and for tools that build bodies in code.
std::string check_body(const pkmdyn::body_description& body);

}  // namespace pkmdyn::gen
