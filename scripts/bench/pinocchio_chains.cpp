// Same-machine benchmark of Pinocchio (C++ API) on the spatial revolute chains chain3d_N, so
// that the project's generated dynamics can be reported as ratios to Pinocchio.
//
// Measures, per call, the median over 7 batches (each >= 0.5 s, after a warm-up) of
//   pinocchio::aba                   forward dynamics, plain ABA, Convention::LOCAL (the default)
//   pinocchio::computeABADerivatives d(ddq)/dq, d(ddq)/dv and Minv (= d(ddq)/dtau)
//   pinocchio::crba                  joint-space inertia matrix (upper triangle), Convention::LOCAL
//   pinocchio::rnea                  inverse dynamics
// cycling over 64 random states (fixed seed): q ~ U[-pi, pi], v ~ U[-3, 3], tau ~ U[-2, 2], and
// for rnea an acceleration a ~ U[-3, 3].  Prints one JSON object on stdout, including under
// "check" the aba accelerations of chain3d_6 at q_k = 0.1 k, v_k = 0.2, tau_k = 0.3 (k = 1..6).
//
// The chain (same conventions as scripts/chain3d_models.py and scripts/fixtures/spatial_references.py):
// joint i turns about an axis of its parent frame, cycling z, y, x (joint 1 about z, 2 about y,
// 3 about x, 4 about z, ...); joint 1 at the ground origin, joint i > 1 at [l_{i-1}, 0, 0] in
// segment i-1's frame, l = 0.5; segment i has mass 1 + 0.1 i, centre of mass [0.25, 0, 0] and
// central inertia diag(0.01, 0.05 + 0.001 (i-1), 0.055 + 0.001 (i-1)); gravity [0, 0, -9.81].
//
// Build and run with scripts/bench/pinocchio_chains.sh (compiles header-only, i.e. the Pinocchio
// templates are instantiated here with our -O3 -march=native, not taken from libpinocchio):
//   scripts/bench/pinocchio_chains.sh [out.json]         # chains 6 12 30
//   /tmp/pinocchio_chains 6 12 30 60                     # the built binary, any N
// The headers come from the pip package `pin` in a venv made with
//   python3 -m venv /tmp/venv-sym && /tmp/venv-sym/bin/pip install pin mujoco
// (plus `pip install cmeel-eigen`, since pin's wheels do not ship the Eigen headers).

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#ifndef BENCH_FLAGS
#define BENCH_FLAGS "unknown"
#endif

using pinocchio::Model;
using pinocchio::Data;
using pinocchio::SE3;
using pinocchio::Inertia;
using Eigen::VectorXd;

static Model chain3d(int n)
{
  Model model;
  model.gravity.linear(Eigen::Vector3d(0.0, 0.0, -9.81));
  pinocchio::JointIndex parent = 0;  // 0 = universe (ground)
  for (int i = 1; i <= n; ++i)
  {
    SE3 placement = SE3::Identity();  // no rotation: the joint axis is an axis of the parent frame
    if (i > 1)
      placement.translation() << 0.5, 0.0, 0.0;
    const std::string name = "joint" + std::to_string(i);
    pinocchio::JointIndex j;
    switch ((i - 1) % 3)
    {
    case 0:
      j = model.addJoint(parent, pinocchio::JointModelRZ(), placement, name);
      break;
    case 1:
      j = model.addJoint(parent, pinocchio::JointModelRY(), placement, name);
      break;
    default:
      j = model.addJoint(parent, pinocchio::JointModelRX(), placement, name);
      break;
    }
    const double di = i - 1;
    // Inertia(mass, com, rotational inertia about the com), all in the joint's (= segment's) frame
    const Inertia body(
      1.0 + 0.1 * i, Eigen::Vector3d(0.25, 0.0, 0.0),
      Eigen::Vector3d(0.01, 0.05 + 0.001 * di, 0.055 + 0.001 * di).asDiagonal().toDenseMatrix());
    model.appendBodyToJoint(j, body, SE3::Identity());
    parent = j;
  }
  return model;
}

// The planar chains nlinkN (scripts/nlink_models.py): every joint about z (the plane's
// normal), joint i > 1 at [0.5, 0, 0] in segment i-1's frame, segment i of mass
// 1 + 0.1 i, centre of mass [0.25, 0, 0], inertia m l^2 / 12 about z (and, to make a valid
// spatial inertia, about x and y, which planar motion never reads), gravity [0, -9.81, 0].
static Model nlink(int n)
{
  Model model;
  model.gravity.linear(Eigen::Vector3d(0.0, -9.81, 0.0));
  pinocchio::JointIndex parent = 0;
  for (int i = 1; i <= n; ++i)
  {
    SE3 placement = SE3::Identity();
    if (i > 1)
      placement.translation() << 0.5, 0.0, 0.0;
    const pinocchio::JointIndex j =
      model.addJoint(parent, pinocchio::JointModelRZ(), placement, "joint" + std::to_string(i));
    const double m = 1.0 + 0.1 * i, inertia = m * 0.25 / 12.0;
    model.appendBodyToJoint(
      j, Inertia(m, Eigen::Vector3d(0.25, 0.0, 0.0), Eigen::Vector3d::Constant(inertia).asDiagonal().toDenseMatrix()),
      SE3::Identity());
    parent = j;
  }
  return model;
}

struct State
{
  VectorXd q, v, tau, a;
};

static std::vector<State> random_states(int nv, int count, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uq(-M_PI, M_PI), uv(-3.0, 3.0), ut(-2.0, 2.0),
    ua(-3.0, 3.0);
  std::vector<State> s(count);
  for (auto & x : s)
  {
    x.q.resize(nv), x.v.resize(nv), x.tau.resize(nv), x.a.resize(nv);
    for (int k = 0; k < nv; ++k)
      x.q[k] = uq(rng), x.v[k] = uv(rng), x.tau[k] = ut(rng), x.a[k] = ua(rng);
  }
  return s;
}

static double checksum = 0.0;  // every result feeds it, and it is printed: no dead-code elimination

// Nanoseconds per call of f(state): warm-up, calibrate repetitions so a batch over all states
// takes >= min_batch_s, then the median of `batches` batches.
template<typename F>
static double time_ns(const std::vector<State> & states, F f, double min_batch_s = 0.5, int batches = 7)
{
  using clock = std::chrono::steady_clock;
  auto run = [&](long reps) {
    const auto t0 = clock::now();
    for (long r = 0; r < reps; ++r)
      for (const State & s : states)
        checksum += f(s);
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  run(10);  // warm-up: caches, branch predictors, page faults in Data
  long reps = 1;
  double t;
  while ((t = run(reps)) < 0.2 * min_batch_s)  // cheap probe, then scale up with margin
    reps *= 2;
  reps = std::max(1L, (long)std::ceil(reps * 1.1 * min_batch_s / t));
  std::vector<double> per_call;
  for (int b = 0; b < batches; ++b)
  {
    double tb = run(reps);
    while (tb < min_batch_s)  // machine got faster (or calibration was short): keep >= 0.5 s
    {
      reps = (long)std::ceil(reps * 1.2 * min_batch_s / tb);
      tb = run(reps);
    }
    per_call.push_back(tb * 1e9 / (double(reps) * states.size()));
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[batches / 2];
}

static void print_vec(const VectorXd & x)
{
  std::printf("[");
  for (int k = 0; k < x.size(); ++k)
    std::printf("%s%.17g", k ? ", " : "", x[k]);
  std::printf("]");
}

int main(int argc, char ** argv)
{
  // N: chain3d_N; pN: the planar nlinkN
  std::vector<int> sizes;
  std::vector<bool> planar;
  for (int k = 1; k < argc; ++k)
  {
    planar.push_back(argv[k][0] == 'p');
    sizes.push_back(std::atoi(argv[k] + (argv[k][0] == 'p' ? 1 : 0)));
  }
  if (sizes.empty())
    sizes = {6, 12, 30, 10, 20}, planar = {false, false, false, true, true};

  std::printf("{\n  \"pinocchio\": \"%s\",\n  \"compiler\": \"g++ %s\",\n  \"flags\": \"%s\",\n",
              PINOCCHIO_VERSION, __VERSION__, BENCH_FLAGS);
  std::printf("  \"aba_convention\": \"LOCAL\",\n  \"states\": 64,\n  \"batches\": 7,\n"
              "  \"min_batch_s\": 0.5,\n  \"rows\": [\n");
  for (size_t r = 0; r < sizes.size(); ++r)
  {
    const int n = sizes[r];
    const Model model = planar[r] ? nlink(n) : chain3d(n);
    Data data(model);
    const auto states = random_states(model.nv, 64, 20240601u + n);

    const double aba_ns = time_ns(states, [&](const State & s) {
      return pinocchio::aba(model, data, s.q, s.v, s.tau, pinocchio::Convention::LOCAL)[0];
    });
    const double abad_ns = time_ns(states, [&](const State & s) {
      pinocchio::computeABADerivatives(model, data, s.q, s.v, s.tau);
      return data.ddq_dq(0, 0) + data.ddq_dv(0, 0) + data.Minv(0, 0);
    });
    const double crba_ns = time_ns(states, [&](const State & s) {
      return pinocchio::crba(model, data, s.q, pinocchio::Convention::LOCAL)(0, model.nv - 1);
    });
    const double rnea_ns = time_ns(states, [&](const State & s) {
      return pinocchio::rnea(model, data, s.q, s.v, s.a)[0];
    });
    std::printf("    {\"model\": \"%s%d\", \"nv\": %d, \"aba_ns\": %.1f, "
                "\"aba_derivatives_ns\": %.1f, \"crba_ns\": %.1f, \"rnea_ns\": %.1f}%s\n",
                planar[r] ? "nlink" : "chain3d_", n, model.nv, aba_ns, abad_ns, crba_ns, rnea_ns, r + 1 < sizes.size() ? "," : "");
    std::fflush(stdout);
  }
  std::printf("  ],\n");

  // Fixed-state check on chain3d_6, and rnea(q, v, aba(q, v, tau)) - tau as a self-consistency test.
  {
    const int n = 6;
    const Model model = chain3d(n);
    Data data(model);
    VectorXd q(n), v = VectorXd::Constant(n, 0.2), tau = VectorXd::Constant(n, 0.3);
    for (int k = 1; k <= n; ++k)
      q[k - 1] = 0.1 * k;
    const VectorXd ddq = pinocchio::aba(model, data, q, v, tau, pinocchio::Convention::LOCAL);
    const double resid = (pinocchio::rnea(model, data, q, v, ddq) - tau).cwiseAbs().maxCoeff();
    std::printf("  \"check\": {\"model\": \"chain3d_6\", \"q\": ");
    print_vec(q);
    std::printf(", \"v\": ");
    print_vec(v);
    std::printf(", \"tau\": ");
    print_vec(tau);
    std::printf(", \"aba_ddq\": ");
    print_vec(ddq);
    std::printf(", \"rnea_residual\": %.3g},\n", resid);
  }
  std::printf("  \"checksum\": %.17g\n}\n", checksum);
  return 0;
}
