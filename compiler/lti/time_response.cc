#include "compiler/lti/time_response.h"

#include <stdexcept>

#include <fmt/format.h>

#include "compiler/lti/discretize.h"

namespace qlcc::lti {
namespace {

// Grid t_k = k T, T = t_final / (samples - 1); the state is propagated by the
// exact ZOH map, so a step input (constant) gives samples of the exact response.
TimeResponse Simulate(const StateSpace& sys, double t_final, int samples, bool impulse) {
  if (samples < 2 || !(t_final > 0.0))
    throw std::logic_error(
        fmt::format("time response: need t_final > 0 and samples >= 2 (got {}, {})", t_final,
                    samples));
  if (sys.B.cols() != 1 || sys.C.rows() != 1)
    throw std::logic_error("time response: the model must be SISO");
  const double step = t_final / (samples - 1);
  const DiscreteStateSpace d = DiscretizeZoh(sys, step);
  TimeResponse response;
  response.t.resize(samples);
  response.y.resize(samples);
  // Impulse: x(0+) = B and no input afterwards (the Dirac part D delta(t) of
  // a non-strictly-proper system is not representable on samples and is left
  // out). Step: x(0) = 0, u = 1.
  Eigen::VectorXd x = impulse ? Eigen::VectorXd(sys.B.col(0)) : Eigen::VectorXd::Zero(sys.order());
  const double u = impulse ? 0.0 : 1.0;
  for (int k = 0; k < samples; ++k) {
    response.t[k] = k * step;
    response.y[k] = (sys.C * x)(0) + sys.D(0, 0) * u;
    x = d.A * x + d.B.col(0) * u;
  }
  return response;
}

}  // namespace

TimeResponse StepResponse(const StateSpace& sys, double t_final, int samples) {
  return Simulate(sys, t_final, samples, false);
}

TimeResponse ImpulseResponse(const StateSpace& sys, double t_final, int samples) {
  return Simulate(sys, t_final, samples, true);
}

}  // namespace qlcc::lti
