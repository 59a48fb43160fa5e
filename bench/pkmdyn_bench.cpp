// pkmdyn_bench: cost per sample of the generated inverse dynamics (fixed mode,
// generated/mepam_fixed.hpp) against the independent MuJoCo reference, on the
// same precomputed states of the paper's trajectory A (201 samples, cycled).
//
//   BM_pipeline_{ki,noc}_{full,base}   platform state -> q, lambda, tau (fused IGM,
//                                      kinematics and dynamics)
//   BM_idm_{ki}_{full,base}            full state (leg q, qd, qdd and platform) -> lambda
//   BM_mujoco_mepam/stages:k           the fair MuJoCo baseline (bench/mujoco_baseline.hpp):
//   BM_mujoco_gough_stewart/stages:k   full state -> lambda by MuJoCo's own stages 1..k
//                                      (k = 6: all of it, the baseline), fixed-size
//                                      matrices, no allocation; a stage's share is the
//                                      difference of consecutive k
//   BM_mujoco_through_reference_wrapper  full state -> lambda through
//                                      mujoco_reference::inverse_dynamics (position and
//                                      velocity stages, mj_rne, mj_jac, MatrixXd
//                                      allocated per call, 15x15 FullPivLU): not a baseline
//   BM_mujoco_through_reference_wrapper_from_platform  runtime::solve_kinematics + the above
//   BM_pipeline_ki_base_batch1024      1024 samples per iteration (items_per_second), SoA
//                                      on lanes<double, 4> (pkmdyn/batch.hpp)
//   BM_pipeline_ki_base_batch1024_libmvec  the same on lanes<double, 4, libmvec_avx2>,
//                                      an AVX2 build of the batch alone (where the
//                                      configuring machine runs it)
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
#include "pkmdyn/batch.hpp"
#ifdef PKMDYN_BENCH_LIBMVEC
#include "batch_libmvec.hpp"
#endif
#include "mujoco_baseline.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"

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

void BM_mujoco_through_reference_wrapper(benchmark::State& st) {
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

void BM_mujoco_through_reference_wrapper_from_platform(benchmark::State& st) {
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

// The samples' inputs as structure-of-arrays columns, 30 of samples.size().
void fill_columns(const std::vector<platform_sample<double>>& samples, std::vector<double>& in) {
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& x = samples[i];
    const std::array<const double*, 7> args{x.R.data(),    x.p.data(),        x.v.data(),     x.omega.data(),
                                            x.vdot.data(), x.omegadot.data(), x.wrench.data()};
    const int sizes[7] = {9, 3, 3, 3, 3, 3, 6};
    for (int a = 0, c = 0; a < 7; ++a)
      for (int k = 0; k < sizes[a]; ++k, ++c) in[c * n + i] = args[a][k];
  }
}

// 1024 samples per iteration, outputs stored per sample (a controller's or an
// identification's batch), in structure-of-arrays columns: `evaluate(n, in,
// out, status)` is a batch entry point over them.
template <class Evaluate>
void run_batch(benchmark::State& st, Evaluate evaluate) {
  const auto& samples = data().batch;
  const std::size_t n = samples.size();
  // Columns in pkmdyn::simd::pipeline_signature order: R, p, v, omega, vdot,
  // omegadot, wrench (30) -> q, lambda, tau (21).
  std::vector<double> in(30 * n), out(21 * n);
  std::vector<const double*> in_cols;
  std::vector<double*> out_cols;
  for (int c = 0; c < 30; ++c) in_cols.push_back(in.data() + c * n);
  for (int c = 0; c < 21; ++c) out_cols.push_back(out.data() + c * n);
  fill_columns(samples, in);
  std::vector<int> status(n);
  for (auto _ : st) {
    std::size_t failures = evaluate(n, in_cols.data(), out_cols.data(), status.data());
    benchmark::DoNotOptimize(failures);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}

// Evaluated 4 at a time on lanes<double, 4> (pkmdyn/batch.hpp), falling back to
// the library's double instantiation for a block with a failing sample (none here).
void BM_pipeline_ki_base_batch1024(benchmark::State& st) {
  run_batch(st, [](std::size_t n, const double* const* in, double* const* out, int* status) {
    const auto f = [](auto... a) { return fx::pipeline_ki_base(a...); };
    return pkmdyn::simd::evaluate_batch(f, pkmdyn::simd::pipeline_signature{}, n, in, out, status);
  });
}

#ifdef PKMDYN_BENCH_LIBMVEC
// The same batch with the transcendental calls on glibc's libmvec, four lanes
// a call, in an AVX2 build of the batch (batch_libmvec.cpp).
void BM_pipeline_ki_base_batch1024_libmvec(benchmark::State& st) {
  run_batch(st, pkmdyn::bench::pipeline_ki_base_batch_libmvec);
}
#endif

}  // namespace

BENCHMARK(BM_pipeline_ki_full);
BENCHMARK(BM_pipeline_noc_full);
BENCHMARK(BM_pipeline_ki_base);
BENCHMARK(BM_pipeline_noc_base);
BENCHMARK(BM_idm_ki_base);
BENCHMARK(BM_idm_ki_full);
BENCHMARK(BM_mujoco_through_reference_wrapper);
BENCHMARK(BM_mujoco_through_reference_wrapper_from_platform);
BENCHMARK(BM_pipeline_ki_base_batch1024);
#ifdef PKMDYN_BENCH_LIBMVEC
BENCHMARK(BM_pipeline_ki_base_batch1024_libmvec);
#endif
BENCHMARK(BM_pipeline_ki_base_float);

// --- BM_mj_step_reference: one mj_step of the MuJoCo reference model with its
// loops closed (connect constraints), at the setting of
// tests/reference_simulation_test.cpp (simulation_options' defaults: RK4,
// h = 5e-5 s, solref 1e-4 s), driven along trajectory A by the generated
// idm_ki_full (forces precomputed per step for 1 s; the state is reset to the
// trajectory's start every 1 s of simulated time, outside the timing).
#include "pkmdyn/reference_simulation.hpp"

namespace {

void BM_mj_step_reference(benchmark::State& st) {
  auto& d = data();
  const pkmdyn::reference::simulation_options options;
  pkmdyn::reference::reference_simulation sim(d.mech, d.state.front(), options);
  static const std::vector<Eigen::Matrix<double, 6, 1>> lambda = [&] {
    std::vector<Eigen::Matrix<double, 6, 1>> out;
    const int steps = static_cast<int>(1.0 / options.timestep + 0.5);
    for (int k = 0; k < steps; ++k) {
      const pkmdyn::mechanism_state s =
          pkmdyn::runtime::solve_kinematics(d.mech, pkmdyn::evaluate(d.traj, (k + 0.5) * options.timestep));
      double q[9], qd[9], qdd[9];
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) {
          q[3 * i + j] = s.legs[i].q[j];
          qd[3 * i + j] = s.legs[i].qd[j];
          qdd[3 * i + j] = s.legs[i].qdd[j];
        }
      const auto& p = s.platform;
      Eigen::Matrix<double, 6, 1> l;
      if (fx::idm_ki_full<double>(q, qd, qdd, p.R.data(), p.p.data(), p.v.data(), p.omega.data(), p.vdot.data(),
                                  p.omegadot.data(), s.wrench.data(), l.data()) != 0) {
        std::fprintf(stderr, "pkmdyn_bench: idm_ki_full failed at step %d\n", k);
        std::exit(1);
      }
      out.push_back(l);
    }
    return out;
  }();
  std::size_t i = 0;
  for (auto _ : st) {
    sim.step(lambda[i]);
    if (++i == lambda.size()) {
      st.PauseTiming();
      sim.reset();
      i = 0;
      st.ResumeTiming();
    }
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK(BM_mj_step_reference);

// --- The generated direct dynamic model and one step of the runtime's RK4
// simulation with it (tests/simulation_test.cpp): BM_ddm_{noc,ki}_full give
// qddot_A from the platform pose, twist and lambda (fixed mode);
// BM_simulation_step simulates 1 s of trajectory A open loop at dt = 1e-3 per
// iteration (1000 RK4 steps, each four evaluations of the direct geometry, the
// twist and ddm_noc_full; feed-forward torques precomputed): time per step is
// the iteration time / 1000 (items are steps).
#include "pkmdyn/simulation.hpp"

namespace {

struct ddm_sample {
  platform_sample<double> pl;
  std::array<double, 6> lambda{};
};

const std::vector<ddm_sample>& ddm_samples() {
  static const std::vector<ddm_sample> out = [] {
    std::vector<ddm_sample> v;
    for (const auto& x : data().pl) {
      ddm_sample d;
      d.pl = x;
      std::array<double, 9> q;
      std::array<double, 6> tau;
      if (fx::pipeline_ki_full<double>(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(),
                                       x.omegadot.data(), x.wrench.data(), q.data(), d.lambda.data(), tau.data()) != 0)
        std::exit(1);
      v.push_back(d);
    }
    return v;
  }();
  return out;
}

template <int (*F)(const double*, const double*, const double*, const double*, const double*, const double*, double*,
                   double*)>
void run_ddm(benchmark::State& st) {
  const auto& samples = ddm_samples();
  std::array<double, 6> qdd, tdot;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& d = samples[i];
    benchmark::DoNotOptimize(F(d.pl.R.data(), d.pl.p.data(), d.pl.v.data(), d.pl.omega.data(), d.lambda.data(),
                               d.pl.wrench.data(), qdd.data(), tdot.data()));
    benchmark::DoNotOptimize(qdd);
    if (++i == samples.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_ddm_noc_full(benchmark::State& st) { run_ddm<&fx::ddm_noc_full<double>>(st); }
void BM_ddm_ki_full(benchmark::State& st) { run_ddm<&fx::ddm_ki_full<double>>(st); }

void BM_simulation_step(benchmark::State& st) {
  auto& d = data();
  using pkmdyn::runtime::vector6;
  const pkmdyn::runtime::direct_model direct = [](const pkmdyn::runtime::resolved_state& s, const vector6& lambda) {
    double R[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R[3 * r + c] = s.pose.R(r, c);
    const double wrench[6] = {0, 0, 0, 0, 0, 0};
    vector6 qdd, tdot;
    fx::ddm_noc_full<double>(R, s.pose.p.data(), s.twist.data(), s.twist.data() + 3, lambda.data(), wrench,
                             qdd.data(), tdot.data());
    return qdd;
  };
  // Feed-forward torques of the trajectory, one per step, outside the timing.
  const double dt = 1e-3;
  std::vector<vector6> lambda;
  for (int k = 0; k < 1000; ++k) {
    const auto x = to_sample<double>(pkmdyn::evaluate(d.traj, (k + 0.5) * dt));
    std::array<double, 9> q;
    std::array<double, 6> tau;
    vector6 l;
    fx::pipeline_ki_full<double>(x.R.data(), x.p.data(), x.v.data(), x.omega.data(), x.vdot.data(),
                                 x.omegadot.data(), x.wrench.data(), q.data(), l.data(), tau.data());
    lambda.push_back(l);
  }
  const auto x0 = pkmdyn::runtime::state_of(d.mech, pkmdyn::evaluate(d.traj, 0.0));
  const pkmdyn::runtime::force_law u = [&lambda, dt](double t, const pkmdyn::runtime::resolved_state&) {
    return lambda[std::min<std::size_t>(lambda.size() - 1, static_cast<std::size_t>(t / dt))];
  };
  for (auto _ : st) {
    const auto run = pkmdyn::runtime::simulate(d.mech, 0.0, x0.x, x0.s.pose, dt, 1000, direct, u);
    benchmark::DoNotOptimize(run.back().x.q);
  }
  // Items are steps: 1 s of simulated time per iteration.
  st.SetItemsProcessed(st.iterations() * 1000);
}

}  // namespace

BENCHMARK(BM_ddm_noc_full);
BENCHMARK(BM_ddm_ki_full);
BENCHMARK(BM_simulation_step);

// --- BM_pipeline_transcendentals: the 9 calls of one pipeline_ki_base sample
// alone (per leg: sqrt of 1 - cos^2 beta_b, atan2 of beta_b's sine and cosine
// and of beta_a's; the report's calls for it), on the arguments they see along
// trajectory A: the share of the pipeline they take is this time over
// BM_pipeline_ki_base's.
namespace {

void BM_pipeline_transcendentals(benchmark::State& st) {
  struct args {
    double cb[3], y[6], x[6];
  };
  static const std::vector<args> samples = [] {
    std::vector<args> v;
    for (const auto& s : data().state) {
      args a{};
      for (int i = 0; i < 3; ++i) {
        const auto& q = s.legs[static_cast<std::size_t>(i)].q;
        a.cb[i] = std::cos(q[1]);
        a.y[2 * i] = std::sin(q[0]);
        a.x[2 * i] = std::cos(q[0]);
        a.y[2 * i + 1] = std::sin(q[1]);
        a.x[2 * i + 1] = std::cos(q[1]);
      }
      v.push_back(a);
    }
    return v;
  }();
  std::size_t i = 0;
  for (auto _ : st) {
    const args& a = samples[i];
    double acc = 0;
    for (int k = 0; k < 3; ++k) acc += std::sqrt(1 - a.cb[k] * a.cb[k]);
    for (int k = 0; k < 6; ++k) acc += std::atan2(a.y[k], a.x[k]);
    benchmark::DoNotOptimize(acc);
    if (++i == samples.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK(BM_pipeline_transcendentals);

// --- The fair MuJoCo baseline (bench/mujoco_baseline.hpp) for MEPaM, on the
// states of trajectory A above, and for the Gough-Stewart platform
// (configs/gough-stewart.yaml) along configs/trajectories/gough-stewart.yaml,
// its states completed by the reference from the platform state. Each checks
// once, outside the timing, that its lambda is the reference's.
namespace {

template <int Legs>
struct baseline_case {
  pkmdyn::mechanism_description mech;
  std::unique_ptr<pkmdyn::reference::mujoco_reference> ref;
  std::unique_ptr<pkmdyn::bench::mujoco_baseline<Legs>> baseline;

  baseline_case(const pkmdyn::mechanism_description& m, const std::vector<pkmdyn::mechanism_state>& states,
                const char* name)
      : mech(m), ref(std::make_unique<pkmdyn::reference::mujoco_reference>(mech)) {
    baseline = std::make_unique<pkmdyn::bench::mujoco_baseline<Legs>>(*ref, mech, states);
    double num = 0.0, den = 0.0;
    for (std::size_t s = 0; s < states.size(); ++s) {
      Eigen::Matrix<double, 6, 1> lambda;
      baseline->run(s, 6, lambda);
      const Eigen::Matrix<double, 6, 1> want = ref->inverse_dynamics(states[s]);
      num = std::max(num, (lambda - want).cwiseAbs().maxCoeff());
      den = std::max(den, want.cwiseAbs().maxCoeff());
    }
    if (!(num <= 1e-12 * den)) {
      std::fprintf(stderr, "pkmdyn_bench: the %s MuJoCo baseline and the reference disagree (%.3e relative)\n", name,
                   num / den);
      std::exit(1);
    }
  }
};

baseline_case<3>& mepam_baseline() {
  static baseline_case<3> c(data().mech, data().state, "MEPaM");
  return c;
}

baseline_case<6>& gough_stewart_baseline() {
  static baseline_case<6> c = [] {
    const auto mech = pkmdyn::gen::load_mechanism(PKMDYN_SOURCE_DIR "/configs/gough-stewart.yaml");
    const auto tr = pkmdyn::gen::load_trajectory(PKMDYN_SOURCE_DIR "/configs/trajectories/gough-stewart.yaml");
    pkmdyn::reference::mujoco_reference completer(mech);
    std::vector<pkmdyn::mechanism_state> states;
    for (int s = 0; s < tr.samples; ++s) states.push_back(completer.complete_state(pkmdyn::evaluate(tr, tr.time(s))));
    return baseline_case<6>(mech, states, "Gough-Stewart");
  }();
  return c;
}

template <int Legs>
void run_baseline(benchmark::State& st, pkmdyn::bench::mujoco_baseline<Legs>& b) {
  const int last = static_cast<int>(st.range(0));
  Eigen::Matrix<double, 6, 1> lambda = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t i = 0;
  for (auto _ : st) {
    b.run(i, last, lambda);
    benchmark::DoNotOptimize(lambda.data());
    benchmark::ClobberMemory();
    if (++i == b.samples()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_mujoco_mepam(benchmark::State& st) { run_baseline(st, *mepam_baseline().baseline); }
void BM_mujoco_gough_stewart(benchmark::State& st) { run_baseline(st, *gough_stewart_baseline().baseline); }

}  // namespace

BENCHMARK(BM_mujoco_mepam)->ArgName("stages")->DenseRange(1, 6);
BENCHMARK(BM_mujoco_gough_stewart)->ArgName("stages")->DenseRange(1, 6);

BENCHMARK_MAIN();
