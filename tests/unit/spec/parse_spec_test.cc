#include "compiler/spec/parse_spec.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace qlcc {
namespace {

using nlohmann::ordered_json;

// The spec of the brief (dsl-spec/README.md), as a document to mutate.
ordered_json MaglevDocument() {
  return ordered_json::parse(R"({
    "qlcc": 1,
    "name": "maglev",
    "plant": { "tf": { "num": [-3473.12], "den": [1, 212.615, -980, -208362.7] } },
    "actuator": { "saturation": { "min": -18, "max": 18 } },
    "reference": { "step": { "max": 0.001 } },
    "specs": { "overshoot_pct": 5, "settling_time_s": 0.3, "rise_time_s": 0.2, "steady_state_error": 0.01 },
    "controller": { "architecture": "servo" },
    "implementation": { "sample_time_s": 0.0002, "numeric": "q31", "prefix": "maglev" }
  })");
}

ParseResult Parse(const ordered_json& j) { return ParseSpec(j.dump()); }

// The (pointer, code) pairs of the errors, in order.
std::vector<std::pair<std::string, std::string>> Errors(const ParseResult& r) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Diagnostic& d : r.diagnostics.items()) {
    if (d.severity == Severity::kError) out.emplace_back(d.pointer, d.code);
  }
  return out;
}

using Errs = std::vector<std::pair<std::string, std::string>>;

TEST(ParseSpec, ReadsTheMaglevSpec) {
  ParseResult r = Parse(MaglevDocument());
  ASSERT_TRUE(r.spec.has_value()) << Render("maglev.json", r.diagnostics);
  EXPECT_TRUE(r.diagnostics.items().empty());
  const Spec& s = *r.spec;
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.name, "maglev");
  EXPECT_EQ(s.plant.kind, PlantSpec::Kind::kTf);
  ASSERT_EQ(s.plant.tf.den.size(), 4);
  EXPECT_EQ(s.plant.tf.num(0), -3473.12);
  EXPECT_EQ(s.plant.tf.den(3), -208362.7);
  EXPECT_EQ(s.saturation.min, -18);
  EXPECT_EQ(s.saturation.max, 18);
  EXPECT_TRUE(s.saturation.symmetric());
  EXPECT_EQ(s.reference.kind, Reference::Kind::kStep);
  EXPECT_EQ(s.reference.step_max, 0.001);
  EXPECT_FALSE(s.reference.step_min.has_value());
  EXPECT_EQ(*s.specs.overshoot_pct, 5);
  EXPECT_EQ(*s.specs.steady_state_error, 0.01);
  EXPECT_EQ(s.controller.architecture, Architecture::kServo);
  EXPECT_EQ(s.controller.intent, Intent::kInactive);
  ASSERT_TRUE(s.implementation.has_value());
  EXPECT_EQ(s.implementation->numeric, Numeric::kQ31);
  EXPECT_EQ(s.implementation->prefix, "maglev");
  EXPECT_EQ(s.implementation->sample_time_s, 0.0002);
  EXPECT_FALSE(s.disturbance.has_value());
}

TEST(ParseSpec, ReadsTheOperatingPointAndTheAbsoluteRange) {
  ordered_json j = MaglevDocument();
  j["plant"]["operating_point"] = {{"u0", 1.2}, {"y0", 20}};
  j["actuator"] = {{"range", {{"min", 0}, {"max", 12}}}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  ASSERT_TRUE(r.spec->plant.operating_point.has_value());
  EXPECT_EQ(r.spec->plant.operating_point->u0, 1.2);
  EXPECT_EQ(r.spec->plant.operating_point->y0, 20);
  ASSERT_TRUE(r.spec->actuator_range.has_value());
  EXPECT_EQ(r.spec->actuator_range->min, 0);
  EXPECT_EQ(r.spec->actuator_range->max, 12);
}

TEST(ParseSpec, ReadsThePlantUnits) {
  ordered_json j = MaglevDocument();
  j["plant"]["units"] = {{"input", "V"}, {"output", "m/s^2 (x 1e-3)"}, {"time", "s"}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  EXPECT_EQ(r.spec->plant.units.input, "V");
  EXPECT_EQ(r.spec->plant.units.output, "m/s^2 (x 1e-3)");
  // Without units, both names are empty (the report then says none was given).
  ParseResult plain = Parse(MaglevDocument());
  ASSERT_TRUE(plain.spec.has_value());
  EXPECT_EQ(plain.spec->plant.units.input, "");
  EXPECT_EQ(plain.spec->plant.units.output, "");
}

// Every bad unit is its own error at its own pointer: a name markup or a C
// comment would read, one too long, a leading space, non-ASCII, a time that
// is not seconds, a number, and an unknown key.
TEST(ParseSpec, RejectsUnitNamesThatAreNotNames) {
  const std::pair<ordered_json, Errs> cases[] = {
      {{{"input", "V|A"}}, {{"/plant/units/input", "unit"}}},
      {{{"output", "<b>mm</b>"}}, {{"/plant/units/output", "unit"}}},
      {{{"output", "mm*/"}}, {{"/plant/units/output", "unit"}}},
      {{{"output", "#gm"}}, {{"/plant/units/output", "unit"}}},
      {{{"output", std::string("mm\0", 3)}}, {{"/plant/units/output", "unit"}}},
      {{{"output", "_V_"}}, {{"/plant/units/output", "unit"}}},
      {{{"output", std::string(33, 'm')}}, {{"/plant/units/output", "unit"}}},
      {{{"input", " V"}}, {{"/plant/units/input", "unit"}}},
      {{{"output", ""}}, {{"/plant/units/output", "unit"}}},
      {{{"output", "\u00b5m"}}, {{"/plant/units/output", "unit"}}},
      {{{"time", "ms"}}, {{"/plant/units/time", "unit"}}},
      {{{"input", 5}}, {{"/plant/units/input", "type"}}},
      {{{"inputs", "V"}}, {{"/plant/units/inputs", "unknown-key"}}},
      {{{"input", "V V"}, {"output", "a\nb"}}, {{"/plant/units/output", "unit"}}},
  };
  for (const auto& [units, want] : cases) {
    ordered_json j = MaglevDocument();
    j["plant"]["units"] = units;
    EXPECT_EQ(Errors(Parse(j)), want) << units.dump();
  }
}

TEST(ParseSpec, RangeAndSaturationAreExclusiveAndTheOperatingPointNeedsBothValues) {
  ordered_json both = MaglevDocument();
  both["actuator"]["range"] = {{"min", 0}, {"max", 12}};
  EXPECT_EQ(Errors(Parse(both)), (Errs{{"/actuator/range", "exclusive"}}));
  ordered_json reversed = MaglevDocument();
  reversed["actuator"] = {{"range", {{"min", 12}, {"max", 0}}}};
  EXPECT_EQ(Errors(Parse(reversed)), (Errs{{"/actuator/range/min", "range"}}));
  ordered_json half = MaglevDocument();
  half["plant"]["operating_point"] = {{"u0", 1.2}};
  EXPECT_EQ(Errors(Parse(half)), (Errs{{"/plant/operating_point", "missing-field"}}));
}

TEST(ParseSpec, CollectsEveryErrorOfTheSpec) {
  ordered_json j = MaglevDocument();
  j["actuator"]["saturation"]["min"] = 20;         // min >= max
  j["specs"]["settling_time_s"] = -1;               // not positive
  j["implementation"]["prefix"] = "int";            // a C keyword
  ParseResult r = Parse(j);
  EXPECT_FALSE(r.spec.has_value());
  EXPECT_EQ(Errors(r), (Errs{{"/actuator/saturation/min", "range"},
                             {"/specs/settling_time_s", "range"},
                             {"/implementation/prefix", "identifier"}}));
}

TEST(ParseSpec, UnknownKeysGetADidYouMeanHint) {
  ordered_json j = MaglevDocument();
  j["specs"].erase("overshoot_pct");
  j["specs"]["overshot_pct"] = 5;
  j["colour"] = "red";
  ParseResult r = Parse(j);
  ASSERT_EQ(Errors(r), (Errs{{"/colour", "unknown-key"}, {"/specs/overshot_pct", "unknown-key"}}));
  EXPECT_EQ(r.diagnostics.items()[1].hint, "did you mean \"overshoot_pct\"?");
  EXPECT_NE(r.diagnostics.items()[0].hint.find("known keys here"), std::string::npos);
}

TEST(ParseSpec, RejectsWrongTypesMissingFieldsAndNonFiniteNumbers) {
  ordered_json j = MaglevDocument();
  j["reference"]["step"]["max"] = "0.001";
  j["implementation"].erase("sample_time_s");
  ParseResult r = Parse(j);
  EXPECT_EQ(Errors(r), (Errs{{"/reference/step/max", "type"},
                             {"/implementation", "missing-field"}}));
  // strtod reads 1e999 as infinity; the spec must not accept it, and says where.
  std::string text = MaglevDocument().dump();
  text.replace(text.find("-980"), 4, "1e999");
  ParseResult inf = ParseSpec(text);
  EXPECT_EQ(Errors(inf), (Errs{{"/plant/tf/den/2", "non-finite"}}));
  EXPECT_NE(inf.diagnostics.items()[0].message.find("line 1"), std::string::npos);
}

// reference.step.smallest: a positive magnitude not above the largest step.
TEST(ParseSpec, SmallestStepIsAPositiveMagnitudeWithinTheSteps) {
  ordered_json j = MaglevDocument();
  j["reference"]["step"]["smallest"] = 0.0001;
  ParseResult ok = Parse(j);
  ASSERT_TRUE(ok.spec.has_value());
  EXPECT_EQ(ok.spec->reference.step_smallest, 0.0001);
  j["reference"]["step"]["smallest"] = 0.002;  // max is 0.001
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/reference/step/smallest", "range"}}));
  j["reference"]["step"]["smallest"] = -0.1;
  EXPECT_EQ(Errors(Parse(j)).front().first, "/reference/step/smallest");
}

TEST(ParseSpec, RejectsBadTransferFunctions) {
  ordered_json improper = MaglevDocument();
  improper["plant"]["tf"] = {{"num", {1, 2, 3}}, {"den", {1, 2}}};
  EXPECT_EQ(Errors(Parse(improper)), (Errs{{"/plant/tf/num", "improper"}}));
  ordered_json leading = MaglevDocument();
  leading["plant"]["tf"]["den"] = {0, 1, 2};
  EXPECT_EQ(Errors(Parse(leading)), (Errs{{"/plant/tf/den/0", "leading-zero"}}));
  ordered_json zero = MaglevDocument();
  zero["plant"]["tf"]["den"] = {0};
  EXPECT_EQ(Errors(Parse(zero)), (Errs{{"/plant/tf/den", "zero-polynomial"}}));
  ordered_json empty = MaglevDocument();
  empty["plant"]["tf"]["num"] = ordered_json::array();
  EXPECT_EQ(Errors(Parse(empty)), (Errs{{"/plant/tf/num", "empty"}}));
}

TEST(ParseSpec, ReadsZpkAndChecksConjugatePairs) {
  ordered_json j = MaglevDocument();
  j["plant"] = {{"zpk", {{"zeros", {-1}}, {"poles", {-2, {-1, 3}, {-1, -3}}}, {"gain", 4}}}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  ASSERT_TRUE(r.spec->plant.zpk.has_value());
  EXPECT_EQ(r.spec->plant.kind, PlantSpec::Kind::kZpk);
  EXPECT_EQ(r.spec->plant.zpk->poles.size(), 3u);
  EXPECT_EQ(r.spec->plant.zpk->poles[1], std::complex<double>(-1, 3));
  EXPECT_EQ(r.spec->plant.zpk->gain, 4);

  j["plant"]["zpk"]["poles"] = {-2, {-1, 3}, {-1, 2}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/zpk/poles/1", "conjugate"},
                                    {"/plant/zpk/poles/2", "conjugate"}}));
  j["plant"]["zpk"] = {{"zeros", {-1, -2}}, {"poles", {-3}}, {"gain", 0}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/zpk/gain", "range"}}));
  j["plant"]["zpk"]["gain"] = 1;
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/zpk/zeros", "improper"}}));
}

TEST(ParseSpec, ReadsStateSpaceAndChecksShapes) {
  ordered_json j = MaglevDocument();
  j["plant"] = {{"ss", {{"A", {{0, 1}, {-2, -3}}}, {"B", {{0}, {1}}}, {"C", {{1, 0}}}}}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  ASSERT_TRUE(r.spec->plant.ss.has_value());
  EXPECT_EQ(r.spec->plant.ss->A(1, 0), -2);
  EXPECT_EQ(r.spec->plant.ss->D(0, 0), 0);  // D defaults to 0
  j["plant"]["ss"]["B"] = {{0, 1}};
  j["plant"]["ss"]["A"] = {{0, 1}, {-2}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/ss/A/1", "shape"}}));
  j["plant"]["ss"]["A"] = {{0, 1}, {-2, -3}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/ss/B", "shape"}}));
}

TEST(ParseSpec, ReadsTheStructureOfANonlinearPlant) {
  ordered_json j = MaglevDocument();
  j["plant"] = ordered_json::parse(R"({"nonlinear": {
      "states": ["h", "v", "i"], "input": "u", "output": "h",
      "parameters": {"m": 0.00564, "g": 9.8, "R": 60},
      "equations": ["v", "g - kL*(i/h)^2/m", "(u - R*i)/L"],
      "operating_point": {"h": 0.02}, "output_scale": 1000}})");
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  const NonlinearPlantSpec& nl = *r.spec->plant.nonlinear;
  EXPECT_EQ(nl.states, (std::vector<std::string>{"h", "v", "i"}));
  // Spec order, not alphabetical.
  EXPECT_EQ(nl.parameters[0].first, "m");
  EXPECT_EQ(nl.parameters[2].first, "R");
  EXPECT_EQ(nl.output_scale, 1000);
  EXPECT_EQ(nl.operating_point[0], (std::pair<std::string, double>{"h", 0.02}));
  EXPECT_FALSE(nl.equations_keyed_by_state);
  // Keyed by state, in any order: returned in state order.
  j["plant"]["nonlinear"]["equations"] = {{"i", "(u - R*i)/L"}, {"h", "v"}, {"v", "g"}};
  ParseResult keyed = Parse(j);
  ASSERT_TRUE(keyed.spec.has_value()) << Render("s", keyed.diagnostics);
  EXPECT_EQ(keyed.spec->plant.nonlinear->equations,
            (std::vector<std::string>{"v", "g", "(u - R*i)/L"}));
  EXPECT_TRUE(keyed.spec->plant.nonlinear->equations_keyed_by_state);
  j["plant"]["nonlinear"]["equations"] = {{"h", "v"}, {"vv", "g"}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/nonlinear/equations/vv", "unknown-name"},
                                    {"/plant/nonlinear/equations", "missing-field"},
                                    {"/plant/nonlinear/equations", "missing-field"}}));
  j["plant"]["nonlinear"]["equations"] = {"v"};
  j["plant"]["nonlinear"]["operating_point"] = {{"hh", 0.02}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/nonlinear/equations", "shape"},
                                    {"/plant/nonlinear/operating_point/hh", "unknown-name"}}));
}

TEST(ParseSpec, PlantNeedsExactlyOneForm) {
  ordered_json j = MaglevDocument();
  j["plant"]["zpk"] = {{"poles", {-1}}, {"gain", 1}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant/zpk", "exclusive"}}));
  j["plant"] = ordered_json::object();
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/plant", "missing-field"}}));
}

TEST(ParseSpec, SaturationMustStraddleZero) {
  ordered_json j = MaglevDocument();
  j["actuator"]["saturation"] = {{"min", 0}, {"max", 12}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/actuator/saturation/min", "range"}}));
  j["actuator"]["saturation"] = {{"min", -3}, {"max", -1}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/actuator/saturation/max", "range"}}));
}

TEST(ParseSpec, ReferenceForms) {
  ordered_json j = MaglevDocument();
  j["reference"] = {{"step", {{"max", 2}, {"min", -1}}}};
  ParseResult step = Parse(j);
  ASSERT_TRUE(step.spec.has_value());
  EXPECT_EQ(*step.spec->reference.step_min, -1);
  j["reference"] = {{"random", {{"sigma", 1}, {"bandwidth", 2}}}};
  ParseResult random = Parse(j);
  ASSERT_TRUE(random.spec.has_value());
  EXPECT_EQ(random.spec->reference.kind, Reference::Kind::kRandom);
  EXPECT_EQ(random.spec->reference.random.mean, 0);
  j["reference"]["random"]["sigma"] = 0;
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/reference/random/sigma", "range"}}));
  j["reference"] = {{"step", {{"max", 2}, {"min", 1}}}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/reference/step/min", "range"}}));
}

TEST(ParseSpec, NoReferenceNeedsADisturbance) {
  ordered_json j = MaglevDocument();
  j.erase("reference");
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"", "missing-field"}}));
  j["disturbance"] = {{"random", {{"sigma", 1}, {"bandwidth", 2}, {"mean", 0.5}}}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("s", r.diagnostics);
  EXPECT_EQ(r.spec->reference.kind, Reference::Kind::kNone);
  EXPECT_EQ(r.spec->disturbance->mean, 0.5);
}

TEST(ParseSpec, ControllerArchitectures) {
  ordered_json j = MaglevDocument();
  j["controller"] = {{"architecture", "tf"}, {"tf", {{"num", {22, 200}}, {"den", {0.1, 1}}}}};
  ParseResult tf = Parse(j);
  ASSERT_TRUE(tf.spec.has_value()) << Render("s", tf.diagnostics);
  EXPECT_EQ(tf.spec->controller.tf->num(1), 200);
  j["controller"] = {{"architecture", "fixed"}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/controller", "missing-field"}}));
  j["controller"] = {{"architecture", "servo"}, {"b0", 2}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/controller/b0", "not-applicable"}}));
  j["controller"] = {{"architecture", "adrc"}, {"b0", -3473}, {"observer_bandwidth_ratio", 4}};
  ParseResult adrc = Parse(j);
  ASSERT_TRUE(adrc.spec.has_value());
  EXPECT_EQ(*adrc.spec->controller.b0, -3473);
  EXPECT_EQ(adrc.spec->controller.observer_bandwidth_ratio, 4);
  j["controller"] = {{"architecture", "sevro"}};
  ParseResult typo = Parse(j);
  EXPECT_EQ(Errors(typo), (Errs{{"/controller/architecture", "enum"}}));
  EXPECT_EQ(typo.diagnostics.items()[0].hint, "did you mean \"servo\"?");
  j["controller"] = {{"architecture", "servo"}, {"intent", "boost"}, {"n_min", 1.5}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/controller/n_min", "range"}}));
}

TEST(ParseSpec, ImplementationChecks) {
  ordered_json j = MaglevDocument();
  j["implementation"] = {{"sample_time_s", 0}, {"numeric", "q32"}, {"prefix", "_x"},
                         {"y_range", {1, -1}}, {"force", "yes"}};
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/implementation/sample_time_s", "range"},
                                    {"/implementation/numeric", "enum"},
                                    {"/implementation/prefix", "identifier"},
                                    {"/implementation/y_range", "range"},
                                    {"/implementation/force", "type"}}));
  j.erase("implementation");
  ParseResult none = Parse(j);
  ASSERT_TRUE(none.spec.has_value());
  EXPECT_FALSE(none.spec->implementation.has_value());
}

// layout: tables by default in fixed point, unrolled in floating point
// (the only way the float step is written); "tables" with a float type and
// unknown names are errors at the field.
TEST(ParseSpec, ImplementationLayout) {
  ordered_json j = MaglevDocument();
  ParseResult q31 = Parse(j);
  ASSERT_TRUE(q31.spec.has_value());
  EXPECT_EQ(q31.spec->implementation->layout, ImplementationSpec::Layout::kTables);
  j["implementation"]["layout"] = "unrolled";
  ParseResult unrolled = Parse(j);
  ASSERT_TRUE(unrolled.spec.has_value());
  EXPECT_EQ(unrolled.spec->implementation->layout, ImplementationSpec::Layout::kUnrolled);
  j["implementation"]["layout"] = "table";
  ParseResult typo = Parse(j);
  EXPECT_EQ(Errors(typo), (Errs{{"/implementation/layout", "enum"}}));
  EXPECT_EQ(typo.diagnostics.items()[0].hint, "did you mean \"tables\"?");
  j["implementation"]["layout"] = 3;
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/implementation/layout", "type"}}));
  j["implementation"]["numeric"] = "float32";
  j["implementation"]["layout"] = "tables";
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/implementation/layout", "layout-floating"}}));
  j["implementation"].erase("layout");
  ParseResult float32 = Parse(j);
  ASSERT_TRUE(float32.spec.has_value());
  EXPECT_EQ(float32.spec->implementation->layout, ImplementationSpec::Layout::kUnrolled);
}

TEST(ParseSpec, NameAndVersion) {
  ordered_json j = MaglevDocument();
  j["name"] = "../maglev";
  j["qlcc"] = 2;
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/qlcc", "version"}, {"/name", "name"}}));
}

TEST(ParseSpec, DuplicateKeysAreErrorsAlongsideOthers) {
  const std::string text = R"({"qlcc": 1, "name": "a", "name": "b",
    "plant": {"tf": {"num": [1], "den": [1, 1]}},
    "actuator": {"saturation": {"min": -1, "max": 1}},
    "reference": {"step": {"max": -1}}, "controller": {"architecture": "servo"}})";
  EXPECT_EQ(Errors(ParseSpec(text)), (Errs{{"/name", "duplicate-key"},
                                           {"/reference/step/max", "range"}}));
}

TEST(ParseSpec, NonObjectDocument) {
  EXPECT_EQ(Errors(ParseSpec("[1, 2]")), (Errs{{"", "type"}}));
  EXPECT_EQ(Errors(ParseSpec("{")), (Errs{{"", "json-syntax"}}));
}

TEST(Render, FormatsPointerSeverityAndHint) {
  Diagnostics ds;
  ds.Error("/specs/overshot_pct", "unknown-key", "unknown key \"overshot_pct\" in specs",
           "did you mean \"overshoot_pct\"?");
  ds.Warning("", "w", "whole document");
  Diagnostic syntax;
  syntax.message = "JSON syntax error";
  syntax.line = 3;
  syntax.column = 7;
  ds.Add(syntax);
  EXPECT_EQ(Render("m.json", ds),
            "m.json: /specs/overshot_pct: error: unknown key \"overshot_pct\" in specs\n"
            "m.json: /specs/overshot_pct: note: did you mean \"overshoot_pct\"?\n"
            "m.json: warning: whole document\n"
            "m.json:3:7: error: JSON syntax error\n");
  EXPECT_TRUE(ds.HasErrors());
}

// Load disturbances: one object or an array, steps beside a random one, and
// the specs that bound a load step's response.
TEST(ParseSpec, ReadsLoadStepsBesideAStepReference) {
  ordered_json j = MaglevDocument();
  j["disturbance"] = ordered_json::parse(R"([{"step": {"size": 0.3}}, {"step": {"size": -0.2, "time_s": 0.5}},
                                             {"random": {"sigma": 0.1, "bandwidth": 20}}])");
  j["specs"]["disturbance"] = {{"peak_deviation", 0.2}, {"recovery_time_s", 0.1}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("maglev.json", r.diagnostics);
  const Spec& s = *r.spec;
  ASSERT_EQ(s.load_steps.size(), 2u);
  EXPECT_EQ(s.load_steps[0].size, 0.3);
  EXPECT_FALSE(s.load_steps[0].time_s.has_value());
  EXPECT_EQ(s.load_steps[0].pointer, "/disturbance/0/step");
  EXPECT_EQ(*s.load_steps[1].time_s, 0.5);
  ASSERT_TRUE(s.disturbance.has_value());
  EXPECT_EQ(s.disturbance->sigma, 0.1);
  EXPECT_EQ(*s.specs.disturbance.peak_deviation, 0.2);
  EXPECT_EQ(*s.specs.disturbance.recovery_time_s, 0.1);

  j["disturbance"] = ordered_json::parse(R"({"step": {"size": 0.3}})");
  r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("maglev.json", r.diagnostics);
  ASSERT_EQ(r.spec->load_steps.size(), 1u);
  EXPECT_EQ(r.spec->load_steps[0].pointer, "/disturbance/step");
  EXPECT_FALSE(r.spec->disturbance.has_value());
}

TEST(ParseSpec, RejectsBadLoadDisturbancesAtTheirField) {
  auto errors = [](const char* disturbance, const char* specs = nullptr) {
    ordered_json j = MaglevDocument();
    if (disturbance) j["disturbance"] = ordered_json::parse(disturbance);
    if (specs) j["specs"]["disturbance"] = ordered_json::parse(specs);
    return Errors(Parse(j));
  };
  EXPECT_EQ(errors(R"({"step": {"size": 0}})"), (Errs{{"/disturbance/step/size", "range"}}));
  EXPECT_EQ(errors(R"([{"step": {"size": 1, "time_s": -1}}])"), (Errs{{"/disturbance/0/step/time_s", "range"}}));
  EXPECT_EQ(errors(R"({"step": {"sise": 1}})"),
            (Errs{{"/disturbance/step/sise", "unknown-key"}, {"/disturbance/step", "missing-field"}}));
  EXPECT_EQ(errors(R"([{"random": {"sigma": 1, "bandwidth": 2}}, {"random": {"sigma": 1, "bandwidth": 2}}])"),
            (Errs{{"/disturbance/1/random", "exclusive"}}));
  EXPECT_EQ(errors(R"([{"step": {"size": 1}, "random": {"sigma": 1, "bandwidth": 2}}])"),
            (Errs{{"/disturbance/0/random", "exclusive"}}));
  EXPECT_EQ(errors(R"([])"), (Errs{{"/disturbance", "range"}}));
  // A bound on the response to a load step the spec does not declare.
  EXPECT_EQ(errors(nullptr, R"({"peak_deviation": 1})"), (Errs{{"/specs/disturbance", "not-applicable"}}));
  EXPECT_EQ(errors(R"({"random": {"sigma": 1, "bandwidth": 2}})", R"({"peak_deviation": 1})"),
            (Errs{{"/specs/disturbance", "not-applicable"}}));
  EXPECT_EQ(errors(R"({"step": {"size": 1}})", R"({"recovery_time_s": 0})"),
            (Errs{{"/specs/disturbance/recovery_time_s", "range"}}));
}

// Sensor noise, white or coloured, and the bounds on the random runs.
TEST(ParseSpec, ReadsSensorNoiseAndTheBoundsOfTheRandomRuns) {
  ordered_json j = MaglevDocument();
  j["disturbance"] = ordered_json::parse(R"({"random": {"sigma": 0.1, "bandwidth": 20}})");
  j["noise"] = {{"sigma", 0.02}};
  j["specs"]["noise"] = {{"sigma_u_pct", 5}};
  j["specs"]["disturbance"] = {{"sigma_y", 0.05}};
  ParseResult r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("maglev.json", r.diagnostics);
  ASSERT_TRUE(r.spec->noise.has_value());
  EXPECT_EQ(r.spec->noise->sigma, 0.02);
  EXPECT_FALSE(r.spec->noise->bandwidth.has_value());
  EXPECT_EQ(*r.spec->specs.disturbance.sigma_y, 0.05);
  EXPECT_FALSE(r.spec->specs.disturbance.any());  // sigma_y bounds the random runs, not the load steps
  // 5 % of half the span of the document's limits [-18, 18].
  EXPECT_DOUBLE_EQ(*SigmaULimit(r.spec->specs.noise, r.spec->saturation), 0.9);

  j["noise"] = {{"sigma", 0.02}, {"bandwidth", 300}};
  j["specs"]["noise"] = {{"sigma_u", 0.4}};
  r = Parse(j);
  ASSERT_TRUE(r.spec.has_value()) << Render("maglev.json", r.diagnostics);
  EXPECT_EQ(*r.spec->noise->bandwidth, 300.0);
  EXPECT_EQ(*SigmaULimit(r.spec->specs.noise, r.spec->saturation), 0.4);
}

TEST(ParseSpec, RejectsBadNoiseAtItsField) {
  auto errors = [](const char* noise, const char* noise_specs, const char* disturbance = nullptr,
                   const char* disturbance_specs = nullptr) {
    ordered_json j = MaglevDocument();
    if (noise) j["noise"] = ordered_json::parse(noise);
    if (noise_specs) j["specs"]["noise"] = ordered_json::parse(noise_specs);
    if (disturbance) j["disturbance"] = ordered_json::parse(disturbance);
    if (disturbance_specs) j["specs"]["disturbance"] = ordered_json::parse(disturbance_specs);
    return Errors(Parse(j));
  };
  EXPECT_EQ(errors(R"({"sigma": 0})", nullptr), (Errs{{"/noise/sigma", "range"}}));
  EXPECT_EQ(errors(R"({"sigma": 1, "bandwidth": -1})", nullptr), (Errs{{"/noise/bandwidth", "range"}}));
  EXPECT_EQ(errors(R"({"sigma": 1, "mean": 1})", nullptr), (Errs{{"/noise/mean", "unknown-key"}}));
  EXPECT_EQ(errors(nullptr, R"({"sigma_u": 1})"), (Errs{{"/specs/noise", "not-applicable"}}));
  EXPECT_EQ(errors(nullptr, R"({"sigma_u": 1})", R"({"step": {"size": 1}})"),
            (Errs{{"/specs/noise", "not-applicable"}}));
  // A random load alone is a random input whose command noise may be bounded.
  EXPECT_EQ(errors(nullptr, R"({"sigma_u": 1})", R"({"random": {"sigma": 1, "bandwidth": 2}})"), Errs{});
  EXPECT_EQ(errors(R"({"sigma": 1})", R"({"sigma_u": 1, "sigma_u_pct": 5})"),
            (Errs{{"/specs/noise/sigma_u_pct", "exclusive"}}));
  EXPECT_EQ(errors(R"({"sigma": 1})", R"({})"), (Errs{{"/specs/noise", "missing-field"}}));
  EXPECT_EQ(errors(nullptr, nullptr, R"({"step": {"size": 1}})", R"({"sigma_y": 1})"),
            (Errs{{"/specs/disturbance/sigma_y", "not-applicable"}}));
  EXPECT_EQ(errors(nullptr, nullptr, nullptr, R"({"sigma_y": 1})"),
            (Errs{{"/specs/disturbance/sigma_y", "not-applicable"}}));
}

TEST(ParseSpec, WithoutAReferenceTheDisturbanceMustBeRandom) {
  ordered_json j = MaglevDocument();
  j.erase("reference");
  j["disturbance"] = ordered_json::parse(R"({"step": {"size": 1}})");
  EXPECT_EQ(Errors(Parse(j)), (Errs{{"/disturbance", "missing-field"}}));
}

}  // namespace
}  // namespace qlcc
