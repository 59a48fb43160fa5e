// pkmdyn_bench: cost per sample of the generated inverse dynamics (fixed mode,
// generated/mepam_fixed.hpp) against the independent MuJoCo reference, on the
// same precomputed states of the paper's trajectory A (201 samples, cycled).
//
//   BM_pipeline_{ki,noc}_{full,base}   platform state -> q, lambda, tau (fused IGM,
//                                      kinematics and dynamics)
//   BM_idm_{ki}_{full,base}            full state (leg q, qd, qdd and platform) -> lambda
//   BM_reference_mujoco                full state -> lambda: MuJoCo position and velocity
//                                      stages, mj_rne, loop Jacobians (mj_jac), dense
//                                      15x15 LU solve (mujoco_reference::inverse_dynamics);
//                                      the model is compiled once, outside the loop
//   BM_reference_mujoco_from_platform  runtime::solve_kinematics + the above
//   BM_pipeline_ki_base_batch1024      1024 samples per iteration (items_per_second)
//   BM_pipeline_ki_base_float          the float instantiation
//
// Run from anywhere: the config is read from the source tree.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "mepam_fixed.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"

// The compiled functions are generated_mepam's explicit instantiations (the
// header has no extern declarations): declare them instead of instantiating
// the large templates again here.
#define PKMDYN_BENCH_IDM(name)                                                                                       \
  extern template int pkmdyn::mepam::fixed::name<double>(const double*, const double*, const double*, const double*, \
                                                         const double*, const double*, const double*, const double*, \
                                                         const double*, const double*, double*);
#define PKMDYN_BENCH_PIPELINE(name, T)                                                                               \
  extern template int pkmdyn::mepam::fixed::name<T>(const T*, const T*, const T*, const T*, const T*, const T*,      \
                                                    const T*, T*, T*, T*);
PKMDYN_BENCH_IDM(idm_ki_full)
PKMDYN_BENCH_IDM(idm_ki_base)
PKMDYN_BENCH_PIPELINE(pipeline_ki_full, double)
PKMDYN_BENCH_PIPELINE(pipeline_noc_full, double)
PKMDYN_BENCH_PIPELINE(pipeline_ki_base, double)
PKMDYN_BENCH_PIPELINE(pipeline_noc_base, double)
PKMDYN_BENCH_PIPELINE(pipeline_ki_base, float)
#undef PKMDYN_BENCH_IDM
#undef PKMDYN_BENCH_PIPELINE

namespace {

namespace fx = pkmdyn::mepam::fixed;

template <class T>
struct platform_sample {
  std::array<T, 9> R{};
  std::array<T, 3> p{}, v{}, omega{}, vdot{}, omegadot{};
  std::array<T, 6> wrench{};
};

struct full_sample {
  std::array<double, 9> q{}, qd{}, qdd{};
  platform_sample<double> pl;
};

template <class T>
platform_sample<T> to_sample(const pkmdyn::platform_state& s) {
  platform_sample<T> r;
  for (int k = 0; k < 9; ++k) r.R[k] = static_cast<T>(s.R[k]);
  for (int k = 0; k < 3; ++k) {
    r.p[k] = static_cast<T>(s.p[k]);
    r.v[k] = static_cast<T>(s.v[k]);
    r.omega[k] = static_cast<T>(s.omega[k]);
    r.vdot[k] = static_cast<T>(s.vdot[k]);
    r.omegadot[k] = static_cast<T>(s.omegadot[k]);
  }
  return r;
}

// Everything the benchmarks read, computed once.
struct fixture {
  pkmdyn::mechanism_description mech;
  pkmdyn::trajectory_description traj;
  std::vector<pkmdyn::platform_state> platform;
  std::vector<pkmdyn::mechanism_state> state;
  std::vector<platform_sample<double>> pl;
  std::vector<platform_sample<float>> pl_float;
  std::vector<full_sample> full;
  std::vector<platform_sample<double>> batch;  // 1024 samples of trajectory A
  std::unique_ptr<pkmdyn::reference::mujoco_reference> mujoco;

  fixture() {
    mech = pkmdyn::gen::load_mechanism(PKMDYN_SOURCE_DIR "/configs/mepam.yaml");
    traj = pkmdyn::paper_trajectory('A');
    for (int s = 0; s < traj.samples; ++s) {
      const pkmdyn::platform_state ps = pkmdyn::evaluate(traj, traj.time(s));
      const pkmdyn::mechanism_state ms = pkmdyn::runtime::solve_kinematics(mech, ps);
      platform.push_back(ps);
      state.push_back(ms);
      pl.push_back(to_sample<double>(ps));
      pl_float.push_back(to_sample<float>(ps));
      full_sample f;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          f.q[3 * i + j] = ms.legs[i].q[j];
          f.qd[3 * i + j] = ms.legs[i].qd[j];
          f.qdd[3 * i + j] = ms.legs[i].qdd[j];
        }
      f.pl = pl.back();
      full.push_back(f);
    }
    pkmdyn::trajectory_description tb = traj;
    tb.samples = 1024;
    for (int s = 0; s < tb.samples; ++s) batch.push_back(to_sample<double>(pkmdyn::evaluate(tb, tb.time(s))));
    mujoco = std::make_unique<pkmdyn::reference::mujoco_reference>(mech);

    // What is timed must be right: the compiled model and MuJoCo agree.
    double num = 0.0, den = 0.0;
    for (std::size_t s = 0; s < state.size(); s += 20) {
      std::array<double, 9> q;
      std::array<double, 6> lambda, tau;
      const auto& x = pl[s];
      if (fx::pipeline_ki_full<double>(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(),
                                       x.omegadot.data(), x.wrench.data(), q.data(), lambda.data(), tau.data()) != 0) {
        std::fprintf(stderr, "pkmdyn_bench: pipeline_ki_full failed at sample %zu\n", s);
        std::exit(1);
      }
      const auto ref = mujoco->inverse_dynamics(state[s]);
      for (int k = 0; k < 6; ++k) {
        num = std::max(num, std::abs(lambda[k] - ref[k]));
        den = std::max(den, std::abs(ref[k]));
      }
    }
    if (!(num <= 1e-8 * den)) {
      std::fprintf(stderr, "pkmdyn_bench: generated model and MuJoCo disagree (%.3e relative)\n", num / den);
      std::exit(1);
    }
  }
};

fixture& data() {
  static fixture f;
  return f;
}

template <class T, int (*F)(const T*, const T*, const T*, const T*, const T*, const T*, const T*, T*, T*, T*)>
void run_pipeline(benchmark::State& st, const std::vector<platform_sample<T>>& samples) {
  std::array<T, 9> q;
  std::array<T, 6> lambda, tau;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& x = samples[i];
    int status = F(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(), x.omegadot.data(),
                   x.wrench.data(), q.data(), lambda.data(), tau.data());
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    if (++i == samples.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

template <int (*F)(const double*, const double*, const double*, const double*, const double*, const double*,
                   const double*, const double*, const double*, const double*, double*)>
void run_idm(benchmark::State& st) {
  const auto& samples = data().full;
  std::array<double, 6> lambda;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& x = samples[i];
    int status = F(x.q.data(), x.qd.data(), x.qdd.data(), x.pl.R.data(), x.pl.p.data(), x.pl.v.data(),
                   x.pl.omega.data(), x.pl.vdot.data(), x.pl.omegadot.data(), x.pl.wrench.data(), lambda.data());
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == samples.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_pipeline_ki_full(benchmark::State& st) { run_pipeline<double, &fx::pipeline_ki_full<double>>(st, data().pl); }
void BM_pipeline_noc_full(benchmark::State& st) { run_pipeline<double, &fx::pipeline_noc_full<double>>(st, data().pl); }
void BM_pipeline_ki_base(benchmark::State& st) { run_pipeline<double, &fx::pipeline_ki_base<double>>(st, data().pl); }
void BM_pipeline_noc_base(benchmark::State& st) { run_pipeline<double, &fx::pipeline_noc_base<double>>(st, data().pl); }
void BM_pipeline_ki_base_float(benchmark::State& st) {
  run_pipeline<float, &fx::pipeline_ki_base<float>>(st, data().pl_float);
}
void BM_idm_ki_base(benchmark::State& st) { run_idm<&fx::idm_ki_base<double>>(st); }
void BM_idm_ki_full(benchmark::State& st) { run_idm<&fx::idm_ki_full<double>>(st); }

void BM_reference_mujoco(benchmark::State& st) {
  auto& d = data();
  std::size_t i = 0;
  for (auto _ : st) {
    Eigen::Matrix<double, 6, 1> lambda = d.mujoco->inverse_dynamics(d.state[i]);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == d.state.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_reference_mujoco_from_platform(benchmark::State& st) {
  auto& d = data();
  std::size_t i = 0;
  for (auto _ : st) {
    const pkmdyn::mechanism_state s = pkmdyn::runtime::solve_kinematics(d.mech, d.platform[i]);
    Eigen::Matrix<double, 6, 1> lambda = d.mujoco->inverse_dynamics(s);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == d.platform.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

// 1024 samples per iteration, outputs stored per sample (a controller's or an
// identification's batch). A plain loop over the library's instantiation.
void BM_pipeline_ki_base_batch1024(benchmark::State& st) {
  const auto& samples = data().batch;
  const std::size_t n = samples.size();
  std::vector<std::array<double, 9>> q(n);
  std::vector<std::array<double, 6>> lambda(n), tau(n);
  for (auto _ : st) {
    int failures = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& x = samples[i];
      failures += fx::pipeline_ki_base<double>(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(),
                                               x.omegadot.data(), x.wrench.data(), q[i].data(), lambda[i].data(),
                                               tau[i].data()) != 0;
    }
    benchmark::DoNotOptimize(failures);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}

}  // namespace

BENCHMARK(BM_pipeline_ki_full);
BENCHMARK(BM_pipeline_noc_full);
BENCHMARK(BM_pipeline_ki_base);
BENCHMARK(BM_pipeline_noc_base);
BENCHMARK(BM_idm_ki_base);
BENCHMARK(BM_idm_ki_full);
BENCHMARK(BM_reference_mujoco);
BENCHMARK(BM_reference_mujoco_from_platform);
BENCHMARK(BM_pipeline_ki_base_batch1024);
BENCHMARK(BM_pipeline_ki_base_float);

BENCHMARK_MAIN();
