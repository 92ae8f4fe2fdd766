#include "compiler/design/sampled_closed_loop.h"

#include <cassert>

namespace qlcc::design {
namespace {

struct LoopMatrices {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::MatrixXd C;  // 2 x n: y, u
  Eigen::VectorXd D;  // 2: 0, Dr
};

LoopMatrices Close(const Eigen::MatrixXd& Ap, const Eigen::VectorXd& Bp,
                   const Eigen::RowVectorXd& Cp, const Eigen::MatrixXd& Ac,
                   const Eigen::VectorXd& Br, const Eigen::VectorXd& By,
                   const Eigen::VectorXd& Bv, const Eigen::RowVectorXd& Cc, double Dr, double Dy,
                   double N) {
  const Eigen::Index np = Ap.rows(), nc = Ac.rows(), n = np + nc;
  Eigen::RowVectorXd Cu(n);
  Cu << Dy * Cp, Cc;
  Eigen::VectorXd Bn(n);
  Bn << Bp, Bv;
  LoopMatrices m;
  m.A = Eigen::MatrixXd::Zero(n, n);
  m.A.topLeftCorner(np, np) = Ap;
  m.A.bottomLeftCorner(nc, np) = By * Cp;
  m.A.bottomRightCorner(nc, nc) = Ac;
  m.A += N * Bn * Cu;
  m.B = Eigen::VectorXd::Zero(n);
  m.B.tail(nc) = Br;
  m.B += N * Dr * Bn;
  m.C = Eigen::MatrixXd::Zero(2, n);
  m.C.row(0).head(np) = Cp;
  m.C.row(1) = Cu;
  m.D = Eigen::VectorXd::Zero(2);
  m.D(1) = Dr;
  return m;
}

}  // namespace

lti::DiscreteStateSpace SampledClosedLoop(const lti::DiscreteStateSpace& plant_zoh,
                                          const DiscreteController& c, double N) {
  assert(plant_zoh.B.cols() == 1 && plant_zoh.C.rows() == 1);
  const LoopMatrices m = Close(plant_zoh.A, plant_zoh.B.col(0), plant_zoh.C.row(0), c.Ac, c.Br,
                               c.By, c.Bv, c.Cc, c.Dr, c.Dy, N);
  lti::DiscreteStateSpace loop;
  loop.A = m.A;
  loop.B = m.B;
  loop.C = m.C;
  loop.D = m.D;
  loop.sample_time = c.sample_time;
  return loop;
}

lti::StateSpace ContinuousClosedLoop(const lti::StateSpace& plant, const lti::StateSpace& c,
                                     double N) {
  assert(plant.B.cols() == 1 && plant.C.rows() == 1);
  assert(c.B.cols() == 3 && c.D.cols() == 3);
  const LoopMatrices m = Close(plant.A, plant.B.col(0), plant.C.row(0), c.A, c.B.col(0),
                               c.B.col(1), c.B.col(2), c.C.row(0), c.D(0, 0), c.D(0, 1), N);
  lti::StateSpace loop;
  loop.A = m.A;
  loop.B = m.B;
  loop.C = m.C;
  loop.D = m.D;
  return loop;
}

}  // namespace qlcc::design
