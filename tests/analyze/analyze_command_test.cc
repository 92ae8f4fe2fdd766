// `qlcc analyze` through the real binary: the seed table (qlc-theory.md
// section 10) from --json, the Monte Carlo against the linear theory and the
// measured disagreement of section 9, the maglev with the seed's loop-shaping
// controller (critical N, section 8), the adjoint bandwidth and existence of a
// step reference (sections 3, 4), the S-root locus of a free gain (section
// 5), bad inputs and usage.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct QlccRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs qlcc with `args` from the source directory; stdout and stderr go to
// files (so stderr is not a terminal: no progress line may appear).
QlccRun Qlcc(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("qlcc_analyze_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string("cd '") + QLCC_SOURCE_DIR + "' && '" + QLCC_BINARY + "' " + args + " >'" +
                          (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  QlccRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(dir / "out");
  r.err = ReadAll(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

nlohmann::json AnalyzeJson(const std::string& args, int expected_exit) {
  const QlccRun r = Qlcc("analyze " + args + " --json");
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out << "\n" << r.err;
    return nlohmann::json::object();
  }
}

// |actual - expected| within half a unit of the third significant digit of
// `expected` (the table gives four digits, so its own rounding is 10x smaller).
void ExpectSig3(double actual, double expected, const std::string& what) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(expected))) - 2);
  EXPECT_NEAR(actual, expected, 0.5 * unit) << what;
}

double Get(const nlohmann::json& j, const char* key) { return j.at(key).get<double>(); }

struct SeedRow {
  const char* spec;
  double N;
  std::optional<double> mu_u, sigma_u, asymmetry;
};

// qlc-theory.md section 10, every row, through the reference or the
// disturbance field of the examples.
TEST(QlccAnalyze, SeedTableSection10) {
  const std::vector<SeedRow> rows = {
      {"examples/seed/analysis-reference-sym.json", 0.6562, 0.0, 1.0562, 0.0},
      {"examples/seed/analysis-reference-asym-0p5.json", 0.3094, -0.8862, 1.9705, -0.4647},
      {"examples/seed/analysis-reference-asym-0p2.json", 0.0957, -3.9003, 3.6218, -0.7888},
      {"examples/seed/analysis-disturbance-sym.json", 0.9416, 0.0, 1.0568, 0.0},
      {"examples/seed/analysis-disturbance-asym-1.json", 0.6863, -0.2688, std::nullopt, -0.2925},
      {"examples/seed/analysis-disturbance-asym-0p5.json", 0.2290, -2.6423, std::nullopt, -0.6995},
  };
  for (const SeedRow& row : rows) {
    SCOPED_TRACE(row.spec);
    const nlohmann::json j = AnalyzeJson(std::string(row.spec) + " --no-monte-carlo", 0);
    const auto& sols = j["quasilinear"]["solutions"];
    ASSERT_EQ(sols.size(), 1u) << j.dump(1);
    const auto& s = sols[0];
    ExpectSig3(Get(s, "N"), row.N, "N");
    if (*row.mu_u == 0.0) EXPECT_EQ(Get(s, "mu_u"), 0.0);
    else ExpectSig3(Get(s, "mu_u"), *row.mu_u, "mu_u");
    if (row.sigma_u) ExpectSig3(Get(s, "sigma_u"), *row.sigma_u, "sigma_u");
    if (*row.asymmetry == 0.0) EXPECT_NEAR(Get(s, "asymmetry"), 0.0, 1e-12);
    else ExpectSig3(Get(s, "asymmetry"), *row.asymmetry, "asymmetry");
    EXPECT_LE(Get(s, "residual"), 1e-10);
    for (const char* key : {"m", "sigma_e"}) EXPECT_TRUE(s.contains(key)) << key;
    // Symmetric and zero mean: N = erf(alpha / (sqrt(2) sigma_u)) (section 1).
    if (*row.mu_u == 0.0) {
      const double alpha = j["saturation"]["max"].get<double>();
      EXPECT_NEAR(Get(s, "N"), std::erf(alpha / (std::numbers::sqrt2 * Get(s, "sigma_u"))), 1e-9);
    }
    EXPECT_TRUE(j["monte_carlo"].is_null());
    EXPECT_FALSE(j.contains("existence"));  // no step reference
  }
}

// H2 norm of T(s) = F_1(s) 5 s (s + 10) / (s^2 + 10 s + 50) by the trapezoid
// rule on |T(jw)|^2 (an independent check of the Lyapunov-based figure):
// ||T||^2 = (1/pi) int_0^inf |T(jw)|^2 dw, on w = tan(theta) to cover (0, inf).
double LinearSeedSigmaU() {
  const int n = 200000;
  double sum = 0.0;
  for (int i = 1; i < n; ++i) {
    const double theta = (std::numbers::pi / 2) * i / n;
    const double w = std::tan(theta), dw = 1.0 / (std::cos(theta) * std::cos(theta));
    const std::complex<double> s(0.0, w);
    const std::complex<double> F = std::sqrt(3.0) / (s * s * s + 2.0 * s * s + 2.0 * s + 1.0);
    const std::complex<double> T = F * 5.0 * s * (s + 10.0) / (s * s + 10.0 * s + 50.0);
    sum += std::norm(T) * dw;
  }
  return std::sqrt(sum * (std::numbers::pi / 2) / n / std::numbers::pi);
}

// Saturation 100 sigma_u away: the Monte Carlo must agree with the linear
// theory within 3 % (section 9 measured 0.706 vs 0.711).
TEST(QlccAnalyze, MonteCarloAgreesWithLinearTheoryFarFromSaturation) {
  const nlohmann::json j = AnalyzeJson("examples/seed/analysis-reference-linear.json", 0);
  const double linear = LinearSeedSigmaU();
  EXPECT_NEAR(linear, 0.711, 0.0005);  // qlc-theory.md section 9
  ASSERT_EQ(j["quasilinear"]["solutions"].size(), 1u);
  const auto& s = j["quasilinear"]["solutions"][0];
  EXPECT_NEAR(Get(s, "N"), 1.0, 1e-12);
  EXPECT_NEAR(Get(s, "sigma_u"), linear, 1e-6 * linear);
  ASSERT_TRUE(j["monte_carlo"].is_object()) << j.dump(1);
  const auto& mc = j["monte_carlo"];
  EXPECT_GT(mc["samples"].get<long long>(), 1000000);
  EXPECT_EQ(mc["seed"].get<unsigned long long>(), 20261212u);
  const double simulated = mc["figures"]["sigma_u"]["mean"].get<double>();
  EXPECT_NEAR(simulated, linear, 0.03 * linear);
  EXPECT_NEAR(mc["relative_error"][0]["sigma_u"].get<double>(), (simulated - linear) / linear, 1e-12);
  EXPECT_EQ(mc["figures"]["saturated_fraction"].get<double>(), 0.0);
  EXPECT_LT(mc["figures"]["sigma_u"]["half_width_95"].get<double>(), 0.03 * linear);
}

// The seed's [-1, 1] loop: stochastic linearization predicts sigma_u = 1.056,
// N = 0.656; the simulated loop gives about 1.55 and 0.76 (section 9). The
// command must show that disagreement, not hide it.
TEST(QlccAnalyze, MonteCarloShowsTheMeasuredDisagreementOfSection9) {
  const nlohmann::json j =
      AnalyzeJson("examples/seed/analysis-reference-sym.json --monte-carlo-horizon 4000", 0);
  const auto& mc = j["monte_carlo"];
  ASSERT_TRUE(mc.is_object()) << j.dump(1);
  EXPECT_EQ(mc["options"]["horizon_time_constants"].get<double>(), 4000.0);
  const double sigma_u = mc["figures"]["sigma_u"]["mean"].get<double>();
  EXPECT_NEAR(sigma_u, 1.55, 0.05 * 1.55);
  EXPECT_NEAR(mc["figures"]["N_effective"].get<double>(), 0.76, 0.03);
  ExpectSig3(Get(j["quasilinear"]["solutions"][0], "sigma_u"), 1.056, "predicted sigma_u");
  EXPECT_GT(mc["relative_error"][0]["sigma_u"].get<double>(), 0.3);
}

// The maglev with the seed's loop-shaping controller as a fixed controller.
TEST(QlccAnalyze, MaglevLoopShapingCriticalNAndTwoSolutions) {
  const nlohmann::json j =
      AnalyzeJson("examples/seed/analysis-maglev-loop-shaping.json --monte-carlo-horizon 100", 0);
  const auto& crit = j["quasilinear"]["stability"]["critical_N"];
  ASSERT_EQ(crit.size(), 1u);
  // 0.636105... from the qlc unit test (MaglevQuasilinear.StableAtOneUnstableBelowCriticalN).
  EXPECT_NEAR(crit[0].get<double>(), 0.636105, 5e-7);
  const auto& iv = j["quasilinear"]["stability"]["stable_intervals"];
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_EQ(iv[0]["lower"].get<double>(), crit[0].get<double>());
  EXPECT_EQ(iv[0]["upper"].get<double>(), 1.0);
  // Two solutions, both above the critical N (the jumping phenomenon; the qlc
  // test found N ~ 0.767 and ~ 0.982 at sigma_r = 0.06, Omega = 5).
  const auto& sols = j["quasilinear"]["solutions"];
  ASSERT_EQ(sols.size(), 2u);
  EXPECT_NEAR(Get(sols[0], "N"), 0.767, 0.01);
  EXPECT_NEAR(Get(sols[1], "N"), 0.982, 0.01);
  for (const auto& s : sols) {
    EXPECT_GT(Get(s, "N"), crit[0].get<double>());
    EXPECT_LE(Get(s, "residual"), 1e-10);
    EXPECT_NEAR(Get(s, "N"), std::erf(18.0 / (std::numbers::sqrt2 * Get(s, "sigma_u"))), 1e-9);
  }
  // The real saturated loop does not stay there: the Monte Carlo (fixed seed)
  // diverges -- the open-loop unstable plant escapes through the saturation --
  // and the command says so instead of printing figures.
  ASSERT_TRUE(j["monte_carlo"].is_object()) << j.dump(1);
  EXPECT_FALSE(j["monte_carlo"]["run"].get<bool>());
  EXPECT_TRUE(j["monte_carlo"]["diverged"].get<bool>());
  bool warned = false;
  for (const auto& d : j["diagnostics"]) warned |= d["code"] == "monte-carlo-diverged" && d["severity"] == "warning";
  EXPECT_TRUE(warned) << j["diagnostics"].dump(1);
}

TEST(QlccAnalyze, MaglevHeavyReferenceOnlyBelowCriticalNIsADiagnostic) {
  const QlccRun r = Qlcc("analyze examples/seed/analysis-maglev-loop-shaping-heavy.json --no-monte-carlo");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error: no solution of the quasilinear gain equations with the loop stable"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("0.636105"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("critical N"), std::string::npos) << r.err;
  const nlohmann::json j = AnalyzeJson("examples/seed/analysis-maglev-loop-shaping-heavy.json --no-monte-carlo", 1);
  EXPECT_TRUE(j["quasilinear"]["solutions"].empty());
  ASSERT_FALSE(j["diagnostics"].empty());
  EXPECT_EQ(j["diagnostics"][0]["code"], "no-solution");
}

// A step reference: analysed as sigma_r = the step with the adjoint bandwidth
// of the specs (section 4), computed here from the closed forms.
TEST(QlccAnalyze, StepReferenceUsesAdjointBandwidthAndReportsExistence) {
  const nlohmann::json j =
      AnalyzeJson("examples/seed/analysis-maglev-loop-shaping-step.json --monte-carlo-horizon 100", 0);
  const double os = 0.05, ts = 0.3;
  const double zeta = -std::log(os) / std::sqrt(std::numbers::pi * std::numbers::pi + std::log(os) * std::log(os));
  const double wn = 4.0 / (zeta * ts);
  const double sigma = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
  const double omega_a = std::numbers::sqrt2 * wn * std::exp(-(sigma / wd) * std::atan(wd / sigma));
  const auto& ab = j["adjoint_bandwidth"];
  EXPECT_NEAR(Get(ab, "zeta"), zeta, 1e-9);
  EXPECT_NEAR(Get(ab, "wn"), wn, 1e-9 * wn);
  EXPECT_NEAR(Get(ab, "omega_a"), omega_a, 1e-9 * omega_a);
  EXPECT_EQ(j["reference_class"]["source"], "step");
  EXPECT_EQ(Get(j["reference_class"], "sigma_r"), 0.001);
  EXPECT_EQ(Get(j["reference_class"], "bandwidth"), Get(ab, "omega_a"));
  EXPECT_NE(j["reference_class"]["statement"].get<std::string>().find("Omega_a"), std::string::npos);
  EXPECT_EQ(Get(j["reference"], "bandwidth"), Get(ab, "omega_a"));
  // Existence (section 3): the largest step is 18 P0 = 0.300 m, so 1 mm exists.
  const double p0 = 3473.12 / 208362.7;
  EXPECT_TRUE(j["existence"]["exists"].get<bool>());
  EXPECT_NEAR(Get(j["existence"], "max_step"), 18 * p0, 1e-12);
  // The fixed controller has integral action (C0 = inf): domain P0 [lo, hi].
  EXPECT_NEAR(Get(j["trackable_domain"], "max"), 18 * p0, 1e-12);
  EXPECT_NEAR(Get(j["trackable_domain"], "min"), -18 * p0, 1e-12);
  // A 1 mm reference class leaves the actuator far from its limits: N ~ 1,
  // and the Monte Carlo agrees with the prediction within its own accuracy.
  ASSERT_FALSE(j["quasilinear"]["solutions"].empty());
  const auto& s = j["quasilinear"]["solutions"].back();
  EXPECT_GT(Get(s, "N"), 0.999);
  const auto& mc = j["monte_carlo"];
  ASSERT_TRUE(mc.contains("figures")) << mc.dump(1);
  EXPECT_EQ(mc["figures"]["saturated_fraction"].get<double>(), 0.0);
  const double predicted = Get(s, "sigma_u"), simulated = mc["figures"]["sigma_u"]["mean"].get<double>();
  EXPECT_NEAR(simulated, predicted, 3.0 * mc["figures"]["sigma_u"]["half_width_95"].get<double>() + 0.01 * predicted);
}

// The free gain of architecture "tf": the S-root locus. Property: every
// S-pole is a root of den_C den_P + K N num_C num_P (section 5), evaluated here.
TEST(QlccAnalyze, FreeGainRootLocusPolesSolveTheCharacteristicEquation) {
  const nlohmann::json j = AnalyzeJson("examples/seed/existence-e51-alpha5.json --no-monte-carlo", 0);
  ASSERT_TRUE(j.contains("root_locus")) << j.dump(1);
  const auto& rl = j["root_locus"];
  ASSERT_GT(rl["points"].size(), 10u);
  EXPECT_TRUE(rl.contains("termination_gain"));
  EXPECT_TRUE(rl.contains("truncation"));
  // G_C = (22 s + 200)/(0.1 s + 1), G_P = 1/(s^2 + 0.4 s + 1).
  auto characteristic = [](std::complex<double> s, double ke) {
    return (0.1 * s + 1.0) * (s * s + 0.4 * s + 1.0) + ke * (22.0 * s + 200.0);
  };
  int checked = 0;
  for (const auto& p : rl["points"]) {
    const double K = Get(p, "K");
    for (std::size_t i = 0; i < p["N"].size(); ++i) {
      const double N = p["N"][i].get<double>();
      EXPECT_GT(N, 0.0);
      EXPECT_LE(N, 1.0);
      EXPECT_NEAR(p["effective_gain"][i].get<double>(), K * N, 1e-9 * K * N);
      for (const auto& pole : p["poles"][i]) {
        const std::complex<double> s(pole[0].get<double>(), pole[1].get<double>());
        const double scale = std::abs(characteristic(std::abs(s) + 1.0, K * N));
        EXPECT_LT(std::abs(characteristic(s, K * N)) / scale, 1e-8) << "K = " << K;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_TRUE(j["existence"]["exists"].get<bool>());
  EXPECT_NEAR(Get(j["existence"], "max_step"), 5.0 / 0.99, 1e-12);  // section 3: 5.05
}

TEST(QlccAnalyze, InfeasibleStepIsAnalysedButExitsOne) {
  const nlohmann::json j = AnalyzeJson("examples/seed/existence-e51-alpha0p5.json --no-monte-carlo", 1);
  EXPECT_FALSE(j["existence"]["exists"].get<bool>());
  EXPECT_NEAR(Get(j["existence"], "max_step"), 0.5 / 0.99, 1e-12);  // section 3: 0.505
  bool infeasible = false;
  for (const auto& d : j["diagnostics"]) infeasible |= d["code"] == "infeasible";
  EXPECT_TRUE(infeasible);
}

TEST(QlccAnalyze, ControllerUnstableForEveryNIsExitOne) {
  const QlccRun r = Qlcc("analyze tests/analyze/cases/bad-unstable-controller.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad-unstable-controller.json: /controller/tf: error: quasilinear gain: the loop is unstable "
                       "for every N"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("note: the controller does not stabilize the plant"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("N ="), std::string::npos) << "a failed analysis prints no solution: " << r.out;
  const nlohmann::json j = AnalyzeJson("tests/analyze/cases/bad-unstable-controller.json", 1);
  EXPECT_FALSE(j["analyzed"].get<bool>());
  EXPECT_EQ(j["diagnostics"][0]["pointer"], "/controller/tf");
}

// sigma 0 and a bandwidth <= 0 (an unstable or degenerate coloring filter)
// never reach the analysis: the validator rejects them (exit 2) at the field.
TEST(QlccAnalyze, ZeroSigmaAndBadBandwidthAreRejectedByTheValidator) {
  struct Case {
    const char* file;
    const char* pointer;
  };
  for (const Case& c : {Case{"bad-zero-sigma", "/reference/random/sigma"},
                        Case{"bad-unstable-coloring", "/reference/random/bandwidth"},
                        Case{"bad-zero-bandwidth-disturbance", "/disturbance/random/bandwidth"}}) {
    const QlccRun r = Qlcc(std::string("analyze tests/analyze/cases/") + c.file + ".json --json");
    EXPECT_EQ(r.exit_code, 2) << c.file << r.err;
    EXPECT_NE(r.err.find(std::string(c.pointer) + ": error:"), std::string::npos) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["valid"].get<bool>());
  }
}

TEST(QlccAnalyze, StepWithoutTimeSpecHasNoReferenceClass) {
  const QlccRun r = Qlcc("analyze tests/analyze/cases/bad-step-without-time-spec.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/specs: error:"), std::string::npos) << r.err;
}

TEST(QlccAnalyze, TextSummaryAndNoProgressLineWhenStderrIsAFile) {
  const QlccRun r = Qlcc("analyze examples/seed/analysis-reference-sym.json --monte-carlo-horizon 1000");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* text : {"critical N", "N = 0.656", "residual", "Monte Carlo", "predicted", "simulated", "%"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
  const QlccRun v = Qlcc("analyze examples/seed/analysis-reference-sym.json --monte-carlo-horizon 1000 --verbose");
  for (const char* text : {"+-", "solver: brent", "SRS"}) EXPECT_NE(v.out.find(text), std::string::npos) << text;
}

TEST(QlccAnalyze, JsonIsDeterministic) {
  const std::string args = "analyze examples/seed/analysis-reference-asym-0p5.json --json --monte-carlo-horizon 200";
  const QlccRun a = Qlcc(args), b = Qlcc(args);
  EXPECT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["monte_carlo"]["seed"].get<unsigned long long>(), 20261212u);
  const QlccRun c = Qlcc("analyze examples/seed/analysis-reference-asym-0p5.json --json --monte-carlo-horizon 200 --seed 7");
  EXPECT_EQ(nlohmann::json::parse(c.out)["monte_carlo"]["seed"].get<unsigned long long>(), 7u);
  EXPECT_NE(a.out, c.out);
}

TEST(QlccAnalyze, HelpAndUsageErrors) {
  const QlccRun help = Qlcc("analyze --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: qlcc analyze SPEC"), std::string::npos);
  EXPECT_NE(help.out.find("examples:\n  qlcc analyze examples/"), std::string::npos);
  EXPECT_EQ(Qlcc("analyze").exit_code, 2);
  EXPECT_EQ(Qlcc("analyze examples/seed/analysis-reference-sym.json --frobnicate").exit_code, 2);
  EXPECT_EQ(Qlcc("analyze examples/seed/analysis-reference-sym.json --monte-carlo-horizon -3").exit_code, 2);
  EXPECT_EQ(Qlcc("analyze examples/seed/analysis-reference-sym.json --seed x").exit_code, 2);
  EXPECT_EQ(Qlcc("analyze no/such/spec.json").exit_code, 2);
}

// Servo and ADRC: the designed sampled loop's quasilinear analysis under the
// same keys. Each solution's N is checked here against section 1,
// N = Phi((hi - mu_u)/sigma_u) - Phi((lo - mu_u)/sigma_u), with std::erf.
TEST(QlccAnalyze, DesignedLoopsServoAndAdrc) {
  for (const char* spec : {"examples/maglev/maglev.json", "tests/analyze/cases/maglev-adrc.json"}) {
    SCOPED_TRACE(spec);
    const nlohmann::json j = AnalyzeJson(spec, 0);
    const double lo = -1.2, hi = 10.8;  // the spec's limits
    const auto& sols = j["quasilinear"]["solutions"];
    ASSERT_FALSE(sols.empty()) << j.dump(1);
    auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); };
    for (const auto& s : sols) {
      for (const char* key : {"N", "mu_u", "sigma_u", "m", "asymmetry", "sigma_e", "residual"})
        ASSERT_TRUE(s.contains(key)) << key;
      const double mu = Get(s, "mu_u"), sigma = Get(s, "sigma_u");
      // The residual shown is at least |N - F_N| (it is the max of both equations).
      const double n_error = std::abs(Get(s, "N") - (Phi((hi - mu) / sigma) - Phi((lo - mu) / sigma)));
      EXPECT_GE(Get(s, "residual"), n_error - 1e-12);
      EXPECT_NEAR(Get(s, "asymmetry"), (1.0 - Phi((hi - mu) / sigma)) - Phi((lo - mu) / sigma), 1e-9);
    }
    // Intent "inactive": the principal solution keeps N >= n_min = 0.99, and
    // it is a converged root.
    const auto& principal = j["quasilinear"]["principal"];
    EXPECT_GE(Get(principal, "N"), 0.99);
    EXPECT_LE(Get(principal, "residual"), 1e-9);
    // A design solution that is not a converged root is flagged, not hidden.
    for (const auto& s : sols) {
      if (Get(s, "residual") <= 1e-6) continue;
      bool warned = false;
      for (const auto& d : j["diagnostics"]) warned |= d["code"] == "unconverged-solution";
      EXPECT_TRUE(warned) << "N = " << Get(s, "N");
    }
    // Section 4 for 5 % overshoot and a 0.15 s settling time.
    const double zeta = -std::log(0.05) / std::sqrt(std::numbers::pi * std::numbers::pi + std::log(0.05) * std::log(0.05));
    EXPECT_NEAR(Get(j["adjoint_bandwidth"], "zeta"), zeta, 1e-9);
    EXPECT_NEAR(Get(j["adjoint_bandwidth"], "wn"), 4.0 / (zeta * 0.15), 1e-6);
    EXPECT_EQ(Get(j["reference_class"], "sigma_r"), 2.0);
    EXPECT_TRUE(j["existence"]["exists"].get<bool>());
    EXPECT_TRUE(j["design"]["feasible"].get<bool>());
  }
}

// The seed's maglev problem as stated: no controller exists (section 8), so
// the design stage stops; one explanation, exit 1.
TEST(QlccAnalyze, DesignedLoopInfeasibleExitsOne) {
  const QlccRun r = Qlcc("analyze examples/maglev/maglev-seed.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("0.300035"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("produced no loop"), std::string::npos) << r.err;
}

// The progress line appears only on a terminal: run qlcc under script(1),
// which gives it a pseudo-terminal, for a Monte Carlo of a few seconds
// (40000 time constants: about 3 s on an idle machine, well over the 1 s delay).
TEST(QlccAnalyze, ProgressLineOnATerminalOnlyAndNotWhenQuiet) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed";
  auto under_tty = [](const std::string& extra) {
    const std::string inner = std::string("'") + QLCC_BINARY +
                              "' analyze examples/seed/analysis-reference-linear.json --monte-carlo-horizon 40000 " + extra + " >/dev/null";
    const auto file = std::filesystem::temp_directory_path() / ("qlcc_analyze_tty_" + std::to_string(::getpid()));
    const std::string cmd = std::string("cd '") + QLCC_SOURCE_DIR + "' && script -q -c \"" + inner +
                            "\" /dev/null </dev/null >'" + file.string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    const std::string text = ReadAll(file);
    std::filesystem::remove(file);
    return text;
  };
  const std::string shown = under_tty("");
  EXPECT_NE(shown.find("qlcc analyze: Monte Carlo of the saturated loop... (1 s)"), std::string::npos) << shown;
  EXPECT_NE(shown.find("\r\033[K"), std::string::npos) << "the line is cleared at the end";
  const std::string quiet = under_tty("--quiet");
  EXPECT_EQ(quiet.find("Monte Carlo of the saturated loop"), std::string::npos) << quiet;
}

}  // namespace
