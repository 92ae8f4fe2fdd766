#pragma once
// A random load disturbance for verification runs: d = mean + sigma (F_Omega w)
// with F_Omega the unit-H2 third-order Butterworth coloring filter
// (qlc-theory.md section 2, qlc/coloring_filter.h) and w unit white noise, sampled exactly at a
// fixed step dt (Van Loan: x_{k+1} = Ad x_k + v_k, v_k ~ N(0, Qd)), so that
// its variance is sigma^2 at every step size. Deterministic: mt19937_64 with
// an explicit seed and Marsaglia's polar method (std::normal_distribution is
// implementation-defined). The same generator as the Monte Carlo of qlc/,
// kept separate because the stages link in one direction only.
#include <cstdint>
#include <random>

#include <Eigen/Dense>

#include "compiler/qlc/gaussian_generator.h"
#include "compiler/spec/spec.h"

namespace qlcc::verify {

using qlc::GaussianGenerator;  // qlc/gaussian_generator.h

class ColoredNoise {
 public:
  // Throws NumericalError if signal.sigma != 0 and bandwidth <= 0, or dt <= 0.
  // The filter starts from its stationary distribution (no warm-up needed).
  ColoredNoise(const RandomSignal& signal, double dt, std::uint64_t seed);
  double Value() const;  // d at the current step
  void Advance();        // to the next step

 private:
  RandomSignal signal_;
  GaussianGenerator gauss_;
  Eigen::Matrix3d Ad_;
  Eigen::Matrix3d G_;  // G G^T = Qd
  Eigen::RowVector3d C_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
};

}  // namespace qlcc::verify
