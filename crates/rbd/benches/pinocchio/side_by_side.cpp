// Pinocchio's timings of the algorithms egait benchmarks (crates/rbd/benches/dynamics.rs), on
// the URDFs given, each as a fixed-base model and with a free-flyer root. Built and run by
// run.sh; medians of 31 rounds of 20000 calls each, at a random configuration in [-1, 1].
//
// CRBA is timed in both of Pinocchio's conventions: LOCAL (its default, body frames) and
// WORLD. Both fill the upper triangle of M only; egait's fills both.
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <vector>

using namespace pinocchio;

template <class F> double median_us(F f, int calls = 20000, int rounds = 31) {
  std::vector<double> per_call;
  for (int r = 0; r < rounds; ++r) {
    auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    auto end = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::micro>(end - start).count() / calls);
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

int main(int argc, char** argv) {
  for (int arg = 1; arg < argc; ++arg) {
    for (int free_flyer = 0; free_flyer < 2; ++free_flyer) {
      Model model;
      if (free_flyer)
        pinocchio::urdf::buildModel(argv[arg], JointModelFreeFlyer(), model);
      else
        pinocchio::urdf::buildModel(argv[arg], model);
      Data data(model);
      Eigen::VectorXd q = randomConfiguration(model, -Eigen::VectorXd::Ones(model.nq),
                                              Eigen::VectorXd::Ones(model.nq));
      Eigen::VectorXd v = Eigen::VectorXd::Random(model.nv), a = Eigen::VectorXd::Random(model.nv);
      double crba_local = median_us([&] { crba(model, data, q, Convention::LOCAL); });
      double crba_world = median_us([&] { crba(model, data, q, Convention::WORLD); });
      double rnea_us = median_us([&] { rnea(model, data, q, v, a); });
      double fk_us = median_us([&] { forwardKinematics(model, data, q, v, a); });
      double com_us = median_us([&] { jacobianCenterOfMass(model, data, q); });
      std::cout << "  " << argv[arg] << (free_flyer ? " free-flyer" : " fixed") << ", nv " << model.nv
                << ": crba " << crba_local << " us (WORLD " << crba_world << "), rnea " << rnea_us
                << " us, fk with v and a " << fk_us << " us, com jacobian " << com_us << " us\n";
    }
  }
}
