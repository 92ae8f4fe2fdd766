#include "compiler/spec/problem.h"

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/balance_realization.h"
#include "compiler/lti/controllability.h"
#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/polynomial.h"
#include "compiler/spec/nonlinear_plant.h"
#include "compiler/spec/spec_field_reader.h"
#include "compiler/spec/uncertain_plants.h"

namespace qlcc {

namespace {

// G(s) = gain * prod(s - z_i) / prod(s - p_i); ParseSpec checked the
// conjugate pairs PolyFromRoots relies on.
lti::TransferFunction ExpandZpk(const ZpkSpec& zpk) {
  auto to_vector = [](const std::vector<std::complex<double>>& roots) {
    Eigen::VectorXcd v(static_cast<Eigen::Index>(roots.size()));
    for (std::size_t i = 0; i < roots.size(); ++i) v(static_cast<Eigen::Index>(i)) = roots[i];
    return v;
  };
  const lti::Polynomial num = lti::PolyScale(lti::PolyFromRoots(to_vector(zpk.zeros)), zpk.gain);
  const lti::Polynomial den = lti::PolyFromRoots(to_vector(zpk.poles));
  return lti::MakeTransferFunction(num, den);
}

std::string Factor(std::complex<double> p) {
  auto num = [](double v) { return fmt::format("{:.6g}", v); };
  if (p.imag() == 0.0) {
    return p.real() == 0.0 ? "s" : fmt::format("s {} {}", p.real() < 0 ? "+" : "-", num(std::abs(p.real())));
  }
  return fmt::format("s^2 {} {} s + {}", p.real() < 0 ? "+" : "-", num(std::abs(2 * p.real())),
                     num(std::norm(p)));
}

// Modes no controller can stabilize: an unstable or marginal mode
// (Re p >= 0) that the input cannot move or the output cannot see. In a tf or
// zpk plant it is a root common to num and den; in an ss plant the PBH test
// of (A, B) and (A', C'). Such a plant is refused: a design on it would be
// wrong or fail with a message about the realization, not the spec. A stable
// common factor is removed (with a warning), so that the design works on a
// minimal model.
bool CheckHiddenModes(Problem& problem, Diagnostics& diagnostics) {
  const PlantSpec& plant = problem.spec.plant;
  const char* pointer = plant.kind == PlantSpec::Kind::kZpk ? "/plant/zpk" : "/plant/tf";
  auto unstable = [](std::complex<double> p, double scale) { return p.real() > -1e-9 * scale; };
  if (plant.kind == PlantSpec::Kind::kSs) {
    const Eigen::MatrixXd& A = problem.plant_ss.A;
    double scale = 1.0;
    const Eigen::VectorXcd eig = lti::SchurEigenvalues(A);
    for (Eigen::Index i = 0; i < eig.size(); ++i) scale = std::max(scale, std::abs(eig(i)));
    bool ok = true;
    const Eigen::VectorXcd uncontrollable = lti::UncontrollableEigenvalues(A, problem.plant_ss.B);
    const Eigen::VectorXcd unobservable =
        lti::UncontrollableEigenvalues(A.transpose(), problem.plant_ss.C.transpose());
    for (Eigen::Index i = 0; i < uncontrollable.size(); ++i) {
      if (!unstable(uncontrollable(i), scale)) continue;
      diagnostics.Error("/plant/ss/B", "unstabilizable",
                        fmt::format("the plant's mode at s = {:.6g}{} is not stable and the input cannot "
                                    "move it (uncontrollable): no controller can stabilize the plant",
                                    uncontrollable(i).real(),
                                    uncontrollable(i).imag() != 0.0 ? fmt::format(" +- {:.6g}j", std::abs(uncontrollable(i).imag())) : ""),
                        "check A and B (the input must reach every unstable mode), or drop the mode if it is not physical");
      ok = false;
    }
    for (Eigen::Index i = 0; i < unobservable.size(); ++i) {
      if (!unstable(unobservable(i), scale)) continue;
      diagnostics.Error("/plant/ss/C", "undetectable",
                        fmt::format("the plant's mode at s = {:.6g}{} is not stable and the output does "
                                    "not see it (unobservable): no controller can stabilize the plant",
                                    unobservable(i).real(),
                                    unobservable(i).imag() != 0.0 ? fmt::format(" +- {:.6g}j", std::abs(unobservable(i).imag())) : ""),
                        "check A and C (the measurement must see every unstable mode), or drop the mode if it is not physical");
      ok = false;
    }
    return ok;
  }
  if (plant.kind != PlantSpec::Kind::kTf && plant.kind != PlantSpec::Kind::kZpk) return true;
  if (lti::PolyDegree(problem.plant_tf.num) < 1) return true;
  Eigen::VectorXcd zeros = lti::PolyRoots(problem.plant_tf.num);
  Eigen::VectorXcd poles = lti::PolyRoots(problem.plant_tf.den);
  double scale = 1.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) scale = std::max(scale, std::abs(poles(i)));
  std::vector<bool> zero_used(static_cast<std::size_t>(zeros.size()), false);
  std::vector<bool> pole_used(static_cast<std::size_t>(poles.size()), false);
  bool ok = true, reduced = false;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    for (Eigen::Index k = 0; k < zeros.size(); ++k) {
      if (zero_used[k] || std::abs(poles(i) - zeros(k)) > 1e-7 * std::max(1.0, std::abs(poles(i)))) continue;
      zero_used[k] = pole_used[i] = true;
      if (poles(i).imag() < 0.0) break;  // the pair was reported with its other member
      if (unstable(poles(i), scale)) {
        diagnostics.Error(pointer, "unstabilizable",
                          fmt::format("the factor ({}) cancels between the numerator and the denominator: "
                                      "it hides a mode that is not stable, which no controller can stabilize",
                                      Factor(poles(i))),
                          "if the mode is real, the plant cannot be controlled this way; if the "
                          "cancellation is an artefact of the model, remove the factor from both");
        ok = false;
      } else {
        diagnostics.Warning(pointer, "cancellation",
                            fmt::format("the factor ({}) cancels between the numerator and the "
                                        "denominator; it is removed (a stable hidden mode)",
                                        Factor(poles(i))),
                            "write the plant without the common factor");
        reduced = true;
      }
      break;
    }
  }
  if (!ok || !reduced) return ok;
  // The minimal plant: the remaining roots, with the leading coefficients.
  auto rebuild = [](const Eigen::VectorXcd& roots, const std::vector<bool>& used, double lead) {
    std::vector<std::complex<double>> keep;
    for (Eigen::Index i = 0; i < roots.size(); ++i) if (!used[i]) keep.push_back(roots(i));
    Eigen::VectorXcd v(static_cast<Eigen::Index>(keep.size()));
    for (std::size_t i = 0; i < keep.size(); ++i) v(static_cast<Eigen::Index>(i)) = keep[i];
    return lti::PolyScale(lti::PolyFromRoots(v), lead);
  };
  problem.plant_tf = lti::MakeTransferFunction(rebuild(zeros, zero_used, problem.plant_tf.num(0)),
                                               rebuild(poles, pole_used, problem.plant_tf.den(0)));
  problem.plant_ss = lti::ToStateSpace(problem.plant_tf);
  return true;
}

// plant.uncertainty.operating_point: the equilibrium at each corner and
// sample of the range (the named value moved, the others as the spec gives
// them, the rest solved), its output relative to the nominal one and the
// input that holds it. An error at the range when the equations have no
// equilibrium there.
bool FindOperatingLevels(PlantSpec& plant, double nominal_y0, Diagnostics& diagnostics) {
  const PlantSpec::OperatingRange& range = *plant.operating_range;
  std::vector<std::pair<double, std::string>> values = {{range.lo, "corner"}, {range.hi, "corner"}};
  for (double v : RangeSamples(range.lo, range.hi)) values.emplace_back(v, "sample");
  plant.operating_levels.clear();
  for (const auto& [value, kind] : values) {
    NonlinearPlantSpec moved = *plant.nonlinear;
    for (auto& [name, given] : moved.operating_point)
      if (name == range.name) given = value;
    const LinearizationResult at = LinearizeNonlinearPlant(moved);
    if (!at.linearization) {
      diagnostics.Error(
          range.pointer, "no-equilibrium",
          fmt::format("the equations have no isolated equilibrium at {} = {}: {}", range.name, FormatNumber(value),
                      at.diagnostics.items().empty() ? std::string("Newton did not converge")
                                                     : at.diagnostics.items().front().message),
          "narrow the range to operating points the plant can rest at");
      return false;
    }
    plant.operating_levels.push_back({value,
                                      plant.nonlinear->output_scale * at.linearization->operating_point.y - nominal_y0,
                                      at.linearization->operating_point.u, kind});
  }
  return true;
}

// The deviation limits of the design from actuator.range and the operating
// point's input, and the absolute limits the emitted C clamps to. The
// operating point must lie strictly inside the range: at a limit, or
// beyond it, the actuator cannot even hold the plant there.
bool ResolveActuatorLimits(Problem& problem, Diagnostics& diagnostics) {
  Spec& spec = problem.spec;
  SignalOffsets& o = problem.offsets;
  if (!spec.actuator_range) {
    o.u_min = spec.saturation.min + o.u0;
    o.u_max = spec.saturation.max + o.u0;
    return true;
  }
  const ActuatorRange& range = *spec.actuator_range;
  if (!(o.u0 > range.min && o.u0 < range.max)) {
    const bool nonlinear = spec.plant.kind == PlantSpec::Kind::kNonlinear;
    diagnostics.Error(
        "/plant", "operating-point-outside-range",
        fmt::format("the operating point needs the input u0 = {:.6g}{}, {} the actuator range [{:.6g}, {:.6g}] "
                    "(/actuator/range): the actuator cannot hold the plant there",
                    o.u0, nonlinear ? " (the solved equilibrium)" : "",
                    o.u0 == range.min || o.u0 == range.max ? "at the edge of" : "outside", range.min, range.max),
        nonlinear                    ? "move the operating point (/plant/nonlinear/operating_point) or widen the range"
        : spec.plant.operating_point ? "check /plant/operating_point/u0 and /actuator/range (both in absolute units)"
                                     : "without /plant/operating_point the plant sits at u0 = 0: give the operating "
                                       "point {\"u0\", \"y0\"}, or the limits as deviations in "
                                       "/actuator/saturation");
    return false;
  }
  spec.saturation = Saturation{range.min - o.u0, range.max - o.u0};
  o.u_min = range.min;
  o.u_max = range.max;
  return true;
}

}  // namespace

LowerResult Lower(const Spec& spec) {
  LowerResult result;
  Problem problem;
  problem.spec = spec;
  PlantSpec& plant = problem.spec.plant;
  switch (plant.kind) {
    case PlantSpec::Kind::kTf:
      problem.plant_tf = lti::MakeTransferFunction(plant.tf.num, plant.tf.den);
      problem.plant_ss = lti::ToStateSpace(problem.plant_tf);
      break;
    case PlantSpec::Kind::kZpk:
      problem.plant_tf = ExpandZpk(*plant.zpk);
      problem.plant_ss = lti::ToStateSpace(problem.plant_tf);
      break;
    case PlantSpec::Kind::kSs:
      // Balanced (diagonal powers of ten: the same transfer function up to one
      // rounding of each entry):
      // a badly scaled but exact realization, A = [[-1, 1e8], [0, -2]] with
      // B = [0; 1e-8], would otherwise fail the controllability test.
      problem.plant_ss = lti::BalanceRealization(*plant.ss);
      problem.plant_tf = lti::ToTransferFunction(problem.plant_ss);
      break;
    case PlantSpec::Kind::kNonlinear: {
      // Parse the equations, solve the equilibrium, linearize there
      // (deviation variables, output scaled by output_scale).
      LinearizationResult linearized = LinearizeNonlinearPlant(*plant.nonlinear);
      result.diagnostics.Append(linearized.diagnostics);
      if (!linearized.linearization) return result;
      problem.plant_ss = linearized.linearization->model;
      problem.plant_tf = lti::ToTransferFunction(problem.plant_ss);
      problem.offsets.u0 = linearized.linearization->operating_point.u;
      problem.offsets.y0 = plant.nonlinear->output_scale * linearized.linearization->operating_point.y;
      if (plant.operating_range && !FindOperatingLevels(plant, problem.offsets.y0, result.diagnostics)) return result;
      break;
    }
  }
  if (plant.operating_point) {
    problem.offsets.u0 = plant.operating_point->u0;
    problem.offsets.y0 = plant.operating_point->y0;
  }
  if (!ResolveActuatorLimits(problem, result.diagnostics)) return result;
  // Every point of an operating range must be one the actuator can hold:
  // where its input lies outside the limits no controller rests there.
  for (const PlantSpec::OperatingLevel& l : plant.operating_levels) {
    if (l.u > problem.offsets.u_min && l.u < problem.offsets.u_max) continue;
    result.diagnostics.Error(plant.operating_range->pointer, "operating-point-outside-range",
                             fmt::format("at {} = {} the plant rests only with the input {:.6g}, outside the "
                                         "actuator's [{:.6g}, {:.6g}]: no controller holds it there",
                                         plant.operating_range->name, FormatNumber(l.value), l.u, problem.offsets.u_min,
                                         problem.offsets.u_max),
                             "narrow the range, or widen the actuator's");
    return result;
  }
  if (!CheckHiddenModes(problem, result.diagnostics)) return result;
  plant.tf = problem.plant_tf;
  problem.plant_dc = lti::ComputeDcGain(problem.plant_tf);
  result.problem = std::move(problem);
  return result;
}

}  // namespace qlcc
