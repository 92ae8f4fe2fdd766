// Tests of compiler/spec/nonlinear_plant: parsing, equilibrium, linearization
// and the diagnostics of bad nonlinear plants.
#include "compiler/spec/nonlinear_plant.h"

#include <cmath>
#include <complex>
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"
#include "compiler/spec/expression_compiler.h"
#include "compiler/spec/nonlinear_plant_symbolic.h"
#include "compiler/spec/parse_expression.h"

namespace qlcc {
namespace {

// The seed's maglev (qlc-theory.md section 8): kL = L0 h0 = 2.7636 * 0.02.
NonlinearPlantSpec MaglevEquations() {
  NonlinearPlantSpec spec;
  spec.states = {"h", "w", "i"};
  spec.input = "v";
  spec.output = "h";
  spec.parameters = {{"m", 0.00564}, {"R", 60.0}, {"L", 0.2822}, {"kL", 2.7636 * 0.02}, {"g", 9.8}};
  spec.equations = {"w", "g - kL*(i/h)^2/m", "(v - R*i)/L"};
  spec.operating_point = {{"h", 0.02}};
  spec.equations_keyed_by_state = true;
  return spec;
}

// Coefficients (descending) of prod (s - p) for real/complex-pair roots.
std::vector<double> CharacteristicPolynomial(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd roots = lti::SchurEigenvalues(A);
  std::vector<std::complex<double>> c = {1.0};
  for (int k = 0; k < roots.size(); ++k) {
    c.push_back(0.0);
    for (std::size_t j = c.size() - 1; j > 0; --j) c[j] -= roots(k) * c[j - 1];
  }
  std::vector<double> real;
  for (auto z : c) real.push_back(z.real());
  return real;
}

// All messages, for failure output (independent of the renderer).
std::string Messages(const Diagnostics& ds) {
  std::string text;
  for (const Diagnostic& d : ds.items()) text += d.pointer + ": " + d.code + ": " + d.message + "\n";
  return text;
}

const Diagnostic* Find(const Diagnostics& ds, const std::string& code) {
  for (const Diagnostic& d : ds.items())
    if (d.code == code) return &d;
  return nullptr;
}

TEST(CompiledExpression, MatchesGinacEvaluation) {
  GiNaC::realsymbol x("x"), y("y");
  const GiNaC::ex e = GiNaC::pow(x, 2) * GiNaC::exp(-y) + GiNaC::sqrt(x + y) - 3 * GiNaC::pow(y, -3) +
                      GiNaC::sin(x) * GiNaC::tanh(y) + GiNaC::Pi * GiNaC::log(x);
  const CompiledExpression compiled = CompileExpression(e, {x, y});
  const double values[2] = {1.3, 0.7};
  const double expected =
      GiNaC::ex_to<GiNaC::numeric>(e.subs(GiNaC::lst{x == 1.3, y == 0.7}).evalf()).to_double();
  EXPECT_NEAR(compiled.Evaluate(values), expected, 1e-13 * std::abs(expected));
}

// Canonical text: the same whatever order GiNaC keeps the terms in.
TEST(FormatExpression, CanonicalText) {
  GiNaC::realsymbol g("g"), kL("kL"), i("i"), h("h"), m("m");
  GiNaC::symtab names = {{"g", g}, {"kL", kL}, {"i", i}, {"h", h}, {"m", m}};
  const ParsedExpression parsed = ParseExpression("g - kL*(i/h)^2/m", names);
  ASSERT_TRUE(parsed.expression.has_value());
  EXPECT_EQ(FormatExpression(*parsed.expression), "g - i^2*kL/(h^2*m)");
  EXPECT_EQ(FormatExpression(parsed.expression->diff(h)), "2*i^2*kL/(h^3*m)");
  EXPECT_EQ(FormatExpression(GiNaC::sqrt(h) / 2 - GiNaC::exp(-i)), "sqrt(h)/2 - exp(-i)");
}

TEST(CompiledExpression, DivisionByZeroIsNotFiniteAndUnknownSymbolThrows) {
  GiNaC::realsymbol x("x"), z("z");
  const double zero = 0.0;
  EXPECT_FALSE(std::isfinite(CompileExpression(1 / x, {x}).Evaluate(&zero)));
  EXPECT_THROW(CompileExpression(x + z, {x}), NumericalError);
  EXPECT_THROW(CompileExpression(GiNaC::I * x, {x}), NumericalError);
}

TEST(NonlinearPlant, MaglevOperatingPointAndLinearization) {
  const LinearizationResult result = LinearizeNonlinearPlant(MaglevEquations());
  ASSERT_TRUE(result.linearization.has_value()) << Messages(result.diagnostics);
  const Linearization& lin = *result.linearization;
  // Equilibrium: w = 0, kL i^2 / (m h^2) = g -> i = h sqrt(g m / kL) = 0.02 A
  // (qlc-theory.md section 8: I0 = 0.02 A), v = R i = 1.2 V.
  const double i0 = 0.02 * std::sqrt(9.8 * 0.00564 / (2.7636 * 0.02));
  EXPECT_NEAR(lin.operating_point.x(0), 0.02, 1e-15);
  EXPECT_NEAR(lin.operating_point.x(1), 0.0, 1e-12);
  EXPECT_NEAR(lin.operating_point.x(2), i0, 1e-12);
  EXPECT_NEAR(i0, 0.02, 1e-6);
  EXPECT_NEAR(lin.operating_point.u, 60.0 * i0, 1e-10);
  EXPECT_NEAR(lin.operating_point.y, 0.02, 1e-15);
  EXPECT_EQ(lin.operating_point.solved, (std::vector<std::string>{"w", "i", "v"}));
  // Jacobian entries of the theory page: k1 = 2 g / I0 = 980 (here -d w'/di),
  // k2 = 2 g / h0 = 980, R/L, 1/L.
  EXPECT_NEAR(lin.dfdx(0, 1), 1.0, 1e-15);
  EXPECT_NEAR(lin.dfdx(1, 0), 2 * 9.8 / 0.02, 1e-9);
  EXPECT_NEAR(lin.dfdx(1, 2), -2 * 9.8 / i0, 1e-9);
  EXPECT_NEAR(lin.dfdx(2, 2), -60.0 / 0.2822, 1e-12);
  EXPECT_NEAR(lin.dfdu(2), 1.0 / 0.2822, 1e-12);
  EXPECT_EQ(lin.model.C, (Eigen::RowVector3d(1.0, 0.0, 0.0)).matrix());
  EXPECT_EQ(lin.model.D(0, 0), 0.0);

  // Transfer function: relative degree 3, so the numerator is the Markov
  // parameter C A^2 B; the denominator is det(sI - A) from the eigenvalues.
  // Seed / qlc-theory.md: -3473.12 / (s^3 + 212.615 s^2 - 980 s - 208362.7)
  // (the seed rounded 1/L to 3.544, hence 4 significant digits).
  const Eigen::MatrixXd& A = lin.model.A;
  EXPECT_NEAR((lin.model.C * lin.model.B)(0, 0), 0.0, 1e-12);
  EXPECT_NEAR((lin.model.C * A * lin.model.B)(0, 0), 0.0, 1e-12);
  const double numerator = (lin.model.C * A * A * lin.model.B)(0, 0);
  EXPECT_NEAR(numerator / -3473.12, 1.0, 5e-4);
  const std::vector<double> den = CharacteristicPolynomial(A);
  EXPECT_NEAR(den[1] / 212.615, 1.0, 5e-5);
  EXPECT_NEAR(den[2] / -980.0, 1.0, 5e-5);
  EXPECT_NEAR(den[3] / -208362.7, 1.0, 5e-5);
  // Poles -R/L and +-sqrt(2 g / h0) = +-31.305.
  Eigen::VectorXcd poles = lti::SchurEigenvalues(A);
  std::vector<double> re;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(poles(k).imag(), 0.0, 1e-9);
    re.push_back(poles(k).real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], -212.615, 1e-3);
  EXPECT_NEAR(re[1], -31.305, 1e-3);
  EXPECT_NEAR(re[2], 31.305, 1e-3);
  // The same through lti::ToTransferFunction, normalized (monic).
  const lti::TransferFunction tf = lti::Normalized(lti::ToTransferFunction(lin.model));
  ASSERT_EQ(tf.den.size(), 4);
  EXPECT_NEAR(tf.num(tf.num.size() - 1) / -3473.12, 1.0, 5e-4);
  for (int k = 0; k + 1 < tf.num.size(); ++k) EXPECT_NEAR(tf.num(k), 0.0, 1e-9) << k;
  EXPECT_NEAR(tf.den(1) / 212.615, 1.0, 5e-5);
  EXPECT_NEAR(tf.den(2) / -980.0, 1.0, 5e-5);
  EXPECT_NEAR(tf.den(3) / -208362.7, 1.0, 5e-5);
  // The report's symbolic Jacobian keeps parameter names.
  EXPECT_NE(lin.dfdx_symbolic[1][2].find("kL"), std::string::npos) << lin.dfdx_symbolic[1][2];
}

TEST(NonlinearPlant, ToJsonNamesTheOperatingPointAndJacobians) {
  const LinearizationResult result = LinearizeNonlinearPlant(MaglevEquations());
  ASSERT_TRUE(result.linearization.has_value());
  const nlohmann::json j = ToJson(*result.linearization);
  EXPECT_EQ(j["operating_point"]["values"]["h"].get<double>(), 0.02);
  EXPECT_EQ(j["operating_point"]["values"]["v"].get<double>(), result.linearization->operating_point.u);
  EXPECT_EQ(j["operating_point"]["solved"], nlohmann::json({"w", "i", "v"}));
  EXPECT_EQ(j["jacobians"]["df_dx"][1][0].get<double>(), result.linearization->dfdx(1, 0));
  EXPECT_EQ(j["jacobians"]["df_dx_symbolic"][0][1], "1");
  EXPECT_EQ(j["model"]["C"][0][0].get<double>(), 1.0);
}

TEST(NonlinearPlant, OutputScaleScalesOnlyTheOutput) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.output_scale = 1000.0;
  const LinearizationResult result = LinearizeNonlinearPlant(spec);
  ASSERT_TRUE(result.linearization.has_value());
  EXPECT_EQ(result.linearization->model.C(0, 0), 1000.0);
  EXPECT_EQ(result.linearization->dhdx(0), 1.0);
  EXPECT_NEAR(result.linearization->operating_point.y, 0.02, 1e-15);
}

TEST(NonlinearPlant, GivenInputSolvesTheStates) {
  // Give v = 1.2 instead of h: i = v / R, then h = i sqrt(kL / (g m)).
  NonlinearPlantSpec spec = MaglevEquations();
  spec.operating_point = {{"v", 1.2}};
  const LinearizationResult result = LinearizeNonlinearPlant(spec);
  ASSERT_TRUE(result.linearization.has_value()) << Messages(result.diagnostics);
  const double i0 = 1.2 / 60.0;
  EXPECT_NEAR(result.linearization->operating_point.x(2), i0, 1e-14);
  EXPECT_NEAR(result.linearization->operating_point.x(0), i0 * std::sqrt(2.7636 * 0.02 / (9.8 * 0.00564)), 1e-12);
}

TEST(NonlinearPlant, OutputMayDependOnTheInput) {
  // y = x + 2 u: D = 2 (scaled); x' = -x + u, x0 = u0 = 1 (given u = 1).
  NonlinearPlantSpec spec;
  spec.states = {"x"};
  spec.input = "u";
  spec.output = "x + 2*u";
  spec.output_scale = 3.0;
  spec.equations = {"-x + u"};
  spec.operating_point = {{"u", 1.0}};
  const LinearizationResult result = LinearizeNonlinearPlant(spec);
  ASSERT_TRUE(result.linearization.has_value());
  EXPECT_NEAR(result.linearization->operating_point.x(0), 1.0, 1e-14);
  EXPECT_EQ(result.linearization->model.D(0, 0), 6.0);
  EXPECT_EQ(result.linearization->model.C(0, 0), 3.0);
  EXPECT_NEAR(result.linearization->operating_point.y, 3.0, 1e-14);
}

// examples/maglev/maglev-nonlinear.json through ParseSpec and Lower(): the
// lowered plant is the linearization in millimetres (output_scale 1000), so
// its transfer function is 1000 times the theory page's, with the DC gain
// P0 = 1000 * 3473.12 / 208362.7 mm/V (same sign: h is the gap).
TEST(NonlinearPlant, ExampleLowersToTheMaglevInMillimetres) {
  std::ifstream in(std::string(QLCC_SOURCE_DIR) + "/examples/maglev/maglev-nonlinear.json");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  const ParseResult parsed = ParseSpec(text.str());
  ASSERT_TRUE(parsed.spec.has_value()) << Messages(parsed.diagnostics);
  const LowerResult lowered = Lower(*parsed.spec);
  ASSERT_TRUE(lowered.problem.has_value()) << Messages(lowered.diagnostics);
  const lti::TransferFunction tf = lti::Normalized(lowered.problem->plant_tf);
  EXPECT_NEAR(tf.num(tf.num.size() - 1) / -3473120.0, 1.0, 5e-4);
  EXPECT_NEAR(tf.den(3) / -208362.7, 1.0, 5e-5);
  EXPECT_FALSE(lowered.problem->plant_dc.infinite);
  EXPECT_NEAR(lowered.problem->plant_dc.value / (1000 * 3473.12 / 208362.7), 1.0, 5e-4);
}

// --- diagnostics --------------------------------------------------------

Diagnostics Check(const NonlinearPlantSpec& spec) {
  LinearizationResult result = LinearizeNonlinearPlant(spec);
  EXPECT_FALSE(result.linearization.has_value());
  EXPECT_FALSE(result.diagnostics.items().empty());
  return result.diagnostics;
}

TEST(NonlinearPlantDiagnostics, UnknownSymbolWithColumn) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.parameters.pop_back();  // no g
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "unknown-symbol");
  ASSERT_NE(d, nullptr) << Messages(ds);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/equations/w");
  EXPECT_NE(d->message.find("\"g\" at column 1"), std::string::npos) << d->message;
}

TEST(NonlinearPlantDiagnostics, SyntaxErrorsWithColumn) {
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"g - kL*(i/h^2/m", "column 16"},        // unclosed: at the end
           {"g - kL*(i/h))^2/m", "column 13"},      // the stray ')'
           {"g -* kL", "column 4"},                 // '*' after '-'
           {"g - kL i", "column 8"},                // two operands in a row
           {"g - kL*(i/h)'", "column 13"},          // a quote
           {"g - 1.2.3*i", "column 5"},             // malformed number
           {"g - foo(i)", "column 5"},              // unknown function
       }) {
    NonlinearPlantSpec spec = MaglevEquations();
    spec.equations[1] = c.text;
    const Diagnostics ds = Check(spec);
    ASSERT_EQ(ds.items().size(), 1u) << Messages(ds);
    EXPECT_EQ(ds.items()[0].pointer, "/plant/nonlinear/equations/w");
    EXPECT_NE(ds.items()[0].message.find(c.expect), std::string::npos) << c.text << ": " << ds.items()[0].message;
  }
}

TEST(NonlinearPlantDiagnostics, MissingEquationAndCount) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.equations[2] = "";
  const Diagnostics ds = Check(spec);
  ASSERT_NE(Find(ds, "missing-equation"), nullptr);
  EXPECT_EQ(Find(ds, "missing-equation")->pointer, "/plant/nonlinear/equations/i");

  spec.equations.pop_back();
  EXPECT_NE(Find(Check(spec), "equation-count"), nullptr);
}

TEST(NonlinearPlantDiagnostics, EquationArrayPointers) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.equations[2] = "(v - R*i)/L +";
  spec.equations_keyed_by_state = false;
  const LinearizationResult result = LinearizeNonlinearPlant(spec);
  ASSERT_EQ(result.diagnostics.items().size(), 1u);
  EXPECT_EQ(result.diagnostics.items()[0].pointer, "/plant/nonlinear/equations/2");
}

TEST(NonlinearPlantDiagnostics, NotFiniteAtTheOperatingPoint) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.operating_point = {{"h", 0.0}};  // (i/h)^2 divides by zero whatever i
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "not-finite");
  ASSERT_NE(d, nullptr) << Messages(ds);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/equations/w");
  EXPECT_NE(d->message.find("1/h^2 is not finite"), std::string::npos) << d->message;
}

TEST(NonlinearPlantDiagnostics, JacobianNotFinite) {
  // x' = -sqrt(x) + u: equilibrium x = 0 at u = 0, where d sqrt(x)/dx = inf.
  NonlinearPlantSpec spec;
  spec.states = {"x"};
  spec.input = "u";
  spec.output = "x";
  spec.equations = {"-sqrt(x) + u"};
  spec.equations_keyed_by_state = true;
  spec.operating_point = {{"x", 0.0}};
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "not-finite");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/equations/x");
}

TEST(NonlinearPlantDiagnostics, NoEquilibrium) {
  // w' = g + i^2 > 0 for every real i.
  NonlinearPlantSpec spec = MaglevEquations();
  spec.equations[1] = "g + kL*(i/h)^2/m";
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "no-equilibrium");
  ASSERT_NE(d, nullptr) << Messages(ds);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/operating_point");
  EXPECT_NE(d->message.find("residual"), std::string::npos);
  EXPECT_NE(d->message.find("\"w\""), std::string::npos) << d->message;
}

TEST(NonlinearPlantDiagnostics, SingularJacobian) {
  // x1' = x2, x2' = -x2 + u with u given: x1 is free (a line of equilibria).
  NonlinearPlantSpec spec;
  spec.states = {"x1", "x2"};
  spec.input = "u";
  spec.output = "x1";
  spec.equations = {"x2", "-x2 + u"};
  spec.operating_point = {{"u", 0.0}};
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "singular-jacobian");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/operating_point");
}

TEST(NonlinearPlantDiagnostics, OperatingPointCountAndNames) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.operating_point = {{"h", 0.02}, {"v", 1.2}};
  EXPECT_NE(Find(Check(spec), "operating-point-count"), nullptr);
  spec.operating_point = {};
  EXPECT_NE(Find(Check(spec), "operating-point-count"), nullptr);
  spec.operating_point = {{"z", 0.02}};
  const Diagnostics names = Check(spec);
  const Diagnostic* d = Find(names, "operating-point-name");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/operating_point/z");
}

TEST(NonlinearPlantDiagnostics, NamesAndOutput) {
  NonlinearPlantSpec spec = MaglevEquations();
  spec.parameters.push_back({"h", 1.0});
  EXPECT_NE(Find(Check(spec), "duplicate-name"), nullptr);
  spec = MaglevEquations();
  spec.states[1] = "Pi";
  EXPECT_NE(Find(Check(spec), "bad-name"), nullptr);
  spec = MaglevEquations();
  spec.output = "g*2";
  const Diagnostics ds = Check(spec);
  const Diagnostic* d = Find(ds, "output-constant");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->pointer, "/plant/nonlinear/output");
}

}  // namespace
}  // namespace qlcc
