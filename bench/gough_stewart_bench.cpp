// The generated Gough–Stewart models (generated/gough_stewart, fixed mode) on
// the states of configs/trajectories/gough-stewart.yaml, beside
// BM_mujoco_gough_stewart/stages:6 (bench/pkmdyn_bench.cpp) on the same states:
//   BM_idm_ki_base_gough_stewart       full state (18 leg q, qd, qdd and the platform) -> lambda
//   BM_pipeline_ki_base_gough_stewart  platform state -> q, lambda, tau
// Only these two functions of the folder are compiled into the bench
// (bench/CMakeLists.txt); the states come from the runtime's kinematics and the
// results are checked against the MuJoCo reference before anything is timed.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "gough_stewart/fixed/idm_ki_base.hpp"
#include "gough_stewart/fixed/pipeline_ki_base.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/trajectory.hpp"

namespace {

namespace gs = pkmdyn::gough_stewart::fixed;

struct gs_sample {
  std::array<double, 18> q{}, qd{}, qdd{};
  std::array<double, 9> R{};
  std::array<double, 3> p{}, v{}, omega{}, vdot{}, omegadot{};
  std::array<double, 6> wrench{};
};

std::vector<gs_sample> make_samples() {
  const auto mech = pkmdyn::gen::load_mechanism(PKMDYN_SOURCE_DIR "/configs/gough-stewart.yaml");
  const auto tr = pkmdyn::gen::load_trajectory(PKMDYN_SOURCE_DIR "/configs/trajectories/gough-stewart.yaml");
  pkmdyn::reference::mujoco_reference mujoco(mech);
  std::vector<gs_sample> out;
  double num = 0.0, den = 0.0;
  for (int s = 0; s < tr.samples; ++s) {
    const pkmdyn::platform_state ps = pkmdyn::evaluate(tr, tr.time(s));
    const pkmdyn::mechanism_state ms = pkmdyn::runtime::solve_kinematics(mech, ps);
    gs_sample x;
    for (std::size_t i = 0; i < 6; ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        x.q[3 * i + j] = ms.legs[i].q[j];
        x.qd[3 * i + j] = ms.legs[i].qd[j];
        x.qdd[3 * i + j] = ms.legs[i].qdd[j];
      }
    x.R = ps.R;
    x.p = ps.p;
    x.v = ps.v;
    x.omega = ps.omega;
    x.vdot = ps.vdot;
    x.omegadot = ps.omegadot;
    std::array<double, 6> lambda{};
    if (gs::idm_ki_base<double>(x.q.data(), x.qd.data(), x.qdd.data(), x.R.data(), x.p.data(), x.v.data(),
                                x.omega.data(), x.vdot.data(), x.omegadot.data(), x.wrench.data(), lambda.data()) != 0) {
      std::fprintf(stderr, "gough_stewart_bench: idm_ki_base failed at sample %d\n", s);
      std::exit(1);
    }
    const auto want = mujoco.inverse_dynamics(ps);
    for (int k = 0; k < 6; ++k) {
      num = std::max(num, std::abs(lambda[static_cast<std::size_t>(k)] - want[k]));
      den = std::max(den, std::abs(want[k]));
    }
    out.push_back(x);
  }
  if (!(num <= 1e-8 * den)) {
    std::fprintf(stderr, "gough_stewart_bench: generated model and MuJoCo disagree (%.3e relative)\n", num / den);
    std::exit(1);
  }
  return out;
}

const std::vector<gs_sample>& samples() {
  static const std::vector<gs_sample> s = make_samples();
  return s;
}

void BM_idm_ki_base_gough_stewart(benchmark::State& st) {
  const auto& xs = samples();
  std::array<double, 6> lambda{};
  std::size_t i = 0;
  for (auto _ : st) {
    const gs_sample& x = xs[i];
    const int status = gs::idm_ki_base<double>(x.q.data(), x.qd.data(), x.qdd.data(), x.R.data(), x.p.data(),
                                               x.v.data(), x.omega.data(), x.vdot.data(), x.omegadot.data(),
                                               x.wrench.data(), lambda.data());
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == xs.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_pipeline_ki_base_gough_stewart(benchmark::State& st) {
  const auto& xs = samples();
  std::array<double, 18> q{};
  std::array<double, 6> lambda{}, tau{};
  std::size_t i = 0;
  for (auto _ : st) {
    const gs_sample& x = xs[i];
    const int status = gs::pipeline_ki_base<double>(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(),
                                                    x.omegadot.data(), x.wrench.data(), q.data(), lambda.data(),
                                                    tau.data());
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == xs.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK(BM_idm_ki_base_gough_stewart);
BENCHMARK(BM_pipeline_ki_base_gough_stewart);
