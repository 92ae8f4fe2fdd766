// `qlcc check` through the real binary: exit codes, and the --json values
// against closed forms (qlc-theory.md sections 3 and 8) computed here.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

// Runs qlcc with `args` (already shell-quoted where needed) from the source
// directory, capturing stdout and stderr separately.
QlccRun Qlcc(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("qlcc_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string("cd '") + QLCC_SOURCE_DIR + "' && '" + QLCC_BINARY + "' " +
                          args + " >'" + (dir / "out").string() + "' 2>'" +
                          (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  QlccRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(dir / "out");
  r.err = ReadAll(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

nlohmann::json CheckJson(const std::string& spec, int expected_exit) {
  QlccRun r = Qlcc("check " + spec + " --json");
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(QlccCheck, MaglevSeedIsInfeasibleWithMaxStep18P0) {
  const nlohmann::json j = CheckJson("examples/maglev/maglev-seed.json", 1);
  // Section 8: P0 = -3473.12 / -208362.7, the largest step 18 P0 = 0.300 m.
  const double p0 = 3473.12 / 208362.7;
  EXPECT_NEAR(j["plant"]["dc_gain"].get<double>(), p0, 1e-15);
  EXPECT_NEAR(j["plant"]["dc_gain"].get<double>(), 0.016669, 5e-7);
  EXPECT_FALSE(j["existence"]["exists"].get<bool>());
  EXPECT_NEAR(j["existence"]["max_step"].get<double>(), 18 * p0, 1e-12);
  EXPECT_NEAR(j["existence"]["max_step"].get<double>(), 0.300, 5e-4);
  EXPECT_NEAR(j["trackable_domain"]["min"].get<double>(), -18 * p0, 1e-12);
  EXPECT_NEAR(j["trackable_domain"]["max"].get<double>(), 18 * p0, 1e-12);
  EXPECT_TRUE(j["plant"]["unstable"].get<bool>());
  // Poles -212.615, +31.305, -31.305 (section 8), to 4 significant digits,
  // and each a root of the denominator.
  const auto& poles = j["plant"]["poles"];
  ASSERT_EQ(poles.size(), 3u);
  const double expected[3] = {31.305, -31.305, -212.615};  // sorted by real part, descending
  for (int i = 0; i < 3; ++i) {
    const double re = poles[i][0].get<double>();
    EXPECT_NEAR(re, expected[i], 5e-4 * std::abs(expected[i])) << i;
    EXPECT_EQ(poles[i][1].get<double>(), 0.0);
    const double den = ((re + 212.615) * re - 980) * re - 208362.7;
    EXPECT_NEAR(den / 208362.7, 0.0, 1e-9) << i;
  }
  EXPECT_EQ(j["plant"]["unstable_poles"], 1);
  // The verdict is also a diagnostic at the step that cannot be tracked.
  QlccRun text = Qlcc("check examples/maglev/maglev-seed.json");
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_NE(text.err.find("examples/maglev/maglev-seed.json: /reference/step/max: error: no controller"),
            std::string::npos)
      << text.err;
  EXPECT_NE(text.out.find("open-loop unstable"), std::string::npos) << text.out;
}

TEST(QlccCheck, MaglevInMillimetresIsFeasible) {
  const nlohmann::json j = CheckJson("examples/maglev/maglev.json", 0);
  const double p0 = 3473120 / 208362.7;  // mm per volt
  EXPECT_NEAR(j["plant"]["dc_gain"].get<double>(), p0, 1e-11);
  EXPECT_TRUE(j["existence"]["exists"].get<bool>());
  // Coil driver v in [0, 12] V: u in [-1.2, 10.8], outputs P0 [-1.2, 10.8], widened by 1/(1 - 0.01).
  EXPECT_NEAR(j["existence"]["max_step"].get<double>(), 10.8 * p0 / 0.99, 1e-9);
  EXPECT_NEAR(j["existence"]["min_step"].get<double>(), -1.2 * p0 / 0.99, 1e-9);
  EXPECT_NEAR(j["trackable_domain"]["min"].get<double>(), -1.2 * p0, 1e-9);
  EXPECT_NEAR(j["trackable_domain"]["max"].get<double>(), 10.8 * p0, 1e-9);
}

TEST(QlccCheck, SeedExistenceValuesOfSection3) {
  // P0 = 1 for both plants; max step = hi / (1 - e_ss*).
  const nlohmann::json a5 = CheckJson("examples/seed/existence-e51-alpha5.json", 0);
  EXPECT_NEAR(a5["existence"]["max_step"].get<double>(), 5.05, 5e-3);
  EXPECT_NEAR(a5["existence"]["max_step"].get<double>(), 5 / 0.99, 1e-12);
  EXPECT_TRUE(a5["existence"]["exists"].get<bool>());
  const nlohmann::json a05 = CheckJson("examples/seed/existence-e51-alpha0p5.json", 1);
  EXPECT_NEAR(a05["existence"]["max_step"].get<double>(), 0.505, 5e-4);
  EXPECT_FALSE(a05["existence"]["exists"].get<bool>());
  const nlohmann::json e513 = CheckJson("examples/seed/existence-e513.json", 0);
  EXPECT_NEAR(e513["existence"]["max_step"].get<double>(), 1.538, 5e-4);
  EXPECT_NEAR(e513["existence"]["max_step"].get<double>(), 1.5 / 0.975, 1e-12);
  EXPECT_TRUE(e513["existence"]["exists"].get<bool>());
}

// A double integrator 1/s^2 grows without bound under a constant input: it is
// unstable, as report.md says, not marginally stable like 1/s.
TEST(QlccCheck, DoubleIntegratorIsUnstableNotMarginal) {
  const auto spec = std::filesystem::temp_directory_path() / ("qlcc_double_integrator_" + std::to_string(::getpid()) + ".json");
  std::ofstream(spec) << R"({"qlcc": 1, "name": "double-integrator",
    "plant": {"tf": {"num": [1], "den": [1, 0, 0]}},
    "actuator": {"saturation": {"min": -1, "max": 1}},
    "reference": {"step": {"max": 1}},
    "controller": {"architecture": "servo"}})";
  const nlohmann::json j = CheckJson(spec.string(), 0);
  EXPECT_EQ(j["plant"]["marginal_poles"], 2);
  EXPECT_EQ(j["plant"]["unstable_poles"], 0);
  EXPECT_TRUE(j["plant"]["repeated_axis_pole"].get<bool>());
  EXPECT_TRUE(j["plant"]["unstable"].get<bool>());
  const QlccRun text = Qlcc("check " + spec.string());
  EXPECT_NE(text.out.find("stability:        open-loop unstable (2 poles on the imaginary axis, repeated there)"),
            std::string::npos)
      << text.out;
  std::filesystem::remove(spec);
}

TEST(QlccCheck, IntegratingPlantHasInfiniteDcGainAndUnboundedDomain) {
  const nlohmann::json j = CheckJson("examples/seed/analysis-reference-asym-0p2.json", 0);
  EXPECT_EQ(j["plant"]["dc_gain"], "inf");
  EXPECT_TRUE(j["plant"]["dc_gain_infinite"].get<bool>());
  EXPECT_EQ(j["plant"]["integrators"], 1);
  EXPECT_FALSE(j["plant"]["unstable"].get<bool>());
  EXPECT_EQ(j["plant"]["marginal_poles"], 1);
  EXPECT_FALSE(j["plant"]["repeated_axis_pole"].get<bool>());
  EXPECT_EQ(j["trackable_domain"]["min"], "-inf");
  EXPECT_EQ(j["trackable_domain"]["max"], "inf");
  EXPECT_FALSE(j["existence"]["applicable"].get<bool>());  // random reference
  EXPECT_EQ(j["existence"]["max_step"], "inf");
  // The fixed controller's C0 = 5 is used for the domain.
  EXPECT_EQ(j["trackable_domain"]["controller_dc_gain"].get<double>(), 5);
}

TEST(QlccCheck, EveryExampleChecksWithoutInternalError) {
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(QLCC_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".json") continue;
    QlccRun r = Qlcc("check '" + entry.path().string() + "' --json");
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << entry.path() << "\n" << r.err;
    EXPECT_TRUE(nlohmann::json::accept(r.out)) << entry.path();
  }
}

TEST(QlccCheck, InvalidSpecWithJsonStillPrintsOneObject) {
  QlccRun r = Qlcc("check tests/golden/diagnostics/bad-three-errors.json --json");
  EXPECT_EQ(r.exit_code, 2);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_EQ(j["diagnostics"].size(), 3u);
}

TEST(QlccCommandLine, UsageErrorsExitTwoWithAHint) {
  QlccRun unknown = Qlcc("chek examples/maglev/maglev.json");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("did you mean 'check'?"), std::string::npos) << unknown.err;
  QlccRun missing = Qlcc("check does-not-exist.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err,
            "does-not-exist.json: error: cannot read the spec: no such file\n"
            "does-not-exist.json: note: give the path of a JSON spec, e.g. examples/maglev/maglev.json\n");
  QlccRun dir = Qlcc("check examples");
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_NE(dir.err.find("it is a directory"), std::string::npos) << dir.err;
  QlccRun none = Qlcc("");
  EXPECT_EQ(none.exit_code, 2);
  QlccRun option = Qlcc("check examples/maglev/maglev.json --jsn");
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_NE(option.err.find("unknown option '--jsn'"), std::string::npos);
  QlccRun two = Qlcc("check a.json b.json");
  EXPECT_EQ(two.exit_code, 2);
}

TEST(QlccCommandLine, HelpAndVersion) {
  QlccRun help = Qlcc("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  QlccRun check_help = Qlcc("check --help");
  EXPECT_EQ(check_help.exit_code, 0);
  EXPECT_NE(check_help.out.find("usage: qlcc check SPEC [--json]"), std::string::npos);
  EXPECT_NE(check_help.out.find("examples/maglev/maglev.json"), std::string::npos);
  QlccRun version = Qlcc("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("qlcc ", 0), 0u);
}

TEST(QlccCheck, OutputIsDeterministic) {
  QlccRun a = Qlcc("check examples/maglev/maglev.json --json");
  QlccRun b = Qlcc("check examples/maglev/maglev.json --json");
  EXPECT_EQ(a.out, b.out);
  // Numbers round-trip: the DC gain printed is the double computed.
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["plant"]["dc_gain"].get<double>(), 3473120 / 208362.7);
}

}  // namespace
