// Energy functions of the bodies of a serial chain (mepam-model.md section 6,
// Eq. 49 corrected), derived symbolically with GiNaC, and the exact tests the
// base-parameter grouping relies on: "this energy function is constant" and
// "omega_j is always parallel to z_j".
//
// The chains here are small (a leg of three joints, a six-joint arm), so plain
// GiNaC matrices are used, not the straight-line-program builder.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "pkmdyn/description.hpp"

namespace pkmdyn::gen {

// Index of an inertial parameter within a body, order of Eq. 42
// (in a namespace of its own: M, XX ... are common names).
namespace inertial {
enum index : int { XX = 0, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M };
}
// "XX", "XY", ..., "M".
const std::array<std::string, 10>& inertial_names();

// One KK row, T = Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r). The joint
// variable is theta (revolute) or r (prismatic) and replaces that field, which
// is then ignored. The other entries may be exact numbers (Pi multiples for the
// angles) or symbols; exact structural zeros should be given as exact 0.
struct kk_row {
  joint_type type = joint_type::revolute;
  GiNaC::ex gamma = 0, b = 0, alpha = 0, d = 0, theta = 0, r = 0;
};

// Symbolic forward kinematics of a chain fixed to the base (frame 0).
// Vectors are indexed by link j = 0 .. n-1 for frame j+1.
struct chain_kinematics {
  std::vector<kk_row> rows;
  std::vector<GiNaC::symbol> q, qd;      // joint variables and their rates
  std::vector<GiNaC::matrix> transform;  // B_T_j, 4x4
  std::vector<GiNaC::matrix> omega, v;   // 3x1, in frame j: angular velocity, velocity of its origin
};

// Constant rotation and origin of frame j in frame j-1 with the joint variable
// set to `q` (pass 0 for the "zero" pose). R is 3x3, P is 3x1.
void kk_rotation_origin(const kk_row& row, const GiNaC::ex& q, GiNaC::matrix& R, GiNaC::matrix& P);

// Twists by the usual forward recursion (base at rest). `tag` is appended to
// the names of q and qd ("q1" + tag), to keep symbols of different legs apart.
chain_kinematics chain_kinematics_of(const std::vector<kk_row>& rows, const std::string& tag = "");

// The ten energy functions of a body, in [XX .. M] order, from its pose
// B_T (4x4), and its twist (v, omega, 3x1 each) in its own frame; gravity in B.
std::array<GiNaC::ex, 10> energy_functions(const GiNaC::matrix& B_T, const GiNaC::matrix& v,
                                           const GiNaC::matrix& omega, const GiNaC::matrix& gravity);
// Same for link j (0-based) of a chain.
std::array<GiNaC::ex, 10> energy_functions(const chain_kinematics& k, std::size_t j,
                                           const GiNaC::matrix& gravity);

// The energy functions of every link at a numeric state, by a plain double
// forward recursion (no GiNaC on the way: fast, and independent of the
// symbolic derivation). `geometry` gives a value to every symbol of the rows;
// q, qd one entry per joint; gravity in the base frame.
std::vector<std::array<double, 10>> energy_values(const std::vector<kk_row>& rows, const GiNaC::exmap& geometry,
                                                  const std::array<double, 3>& gravity, const std::vector<double>& q,
                                                  const std::vector<double>& qd);

// Canonical form of a polynomial in sin/cos of symbols (and other symbols):
// sin(x)^2 is rewritten as 1 - cos(x)^2 until every sin has degree <= 1. Two
// polynomials are equal as functions iff their reduced forms are.
GiNaC::ex trig_reduce(const GiNaC::ex& e);

// Exact zero test of such a polynomial (trig identities and radical
// arithmetic such as sqrt(2)*sqrt(3) = sqrt(6) included).
bool is_identically_zero(const GiNaC::ex& e);

// True when e depends on no joint variable nor rate of the chain (as a function,
// i.e. after trig_reduce): the energy function is constant.
bool is_constant_on_chain(const GiNaC::ex& e, const chain_kinematics& k);

// omega_j x z_j identically zero (z_j = [0 0 1] in frame j): the angular velocity
// of link j is always along its own z axis.
bool omega_parallel_to_z(const chain_kinematics& k, std::size_t j);

// Rx, Rz (3x3) and hat(a) (a 3x1), small helpers shared with the grouping.
GiNaC::matrix rot_x(const GiNaC::ex& a);
GiNaC::matrix rot_z(const GiNaC::ex& a);
GiNaC::matrix hat(const GiNaC::matrix& a);

}  // namespace pkmdyn::gen
