#include "compiler/verify/spec_miss.h"

#include <cmath>
#include <limits>

#include "compiler/lti/non_finite.h"

namespace qlcc::verify {

namespace {

double CheckMiss(const SpecCheck& c) {
  if (c.pass) return 0.0;
  if (!std::isfinite(c.value)) return kInf;  // never settled, NaN, diverged
  return c.limit > 0.0 ? (c.value - c.limit) / c.limit : c.value - c.limit;
}
}  // namespace

SpecMiss MeasureSpecMiss(const Verification& v) {
  SpecMiss m;
  if (!v.sampled_loop.stable) {
    m.worst = kInf;
    m.total = kInf;
    m.cause = "sampled_loop";
    m.failed_checks = 1;
  }
  auto account = [&m](const std::vector<SpecCheck>& checks, double step) {
    for (const SpecCheck& c : checks) {
      if (c.pass) continue;
      const double miss = CheckMiss(c);
      ++m.failed_checks;
      m.total += miss;
      if ((!m.metric && m.cause.empty()) || miss > m.worst) {
        m.worst = miss;
        m.metric = c.metric;
        m.cause.clear();
        m.step = step;
      }
    }
  };
  for (const StepRun& run : v.runs) account(run.checks, run.step);
  for (const LoadStepRun& run : v.load_steps) account(run.checks, run.load.size);
  for (const RandomRun& run : v.random_runs) account(run.checks, run.level);
  return m;
}

SpecMiss UnsimulatedSpecMiss(const std::string& why) {
  SpecMiss m;
  m.worst = kInf;
  m.total = kInf;
  m.cause = why;
  m.failed_checks = 1;
  return m;
}

std::string WorstMissName(const SpecMiss& miss) {
  if (miss.metric) return MetricKey(*miss.metric);
  return miss.cause;
}

TightestCheck FindTightestCheck(const Verification& v) {
  TightestCheck t;
  auto account = [&t](const std::vector<SpecCheck>& checks) {
    for (const SpecCheck& c : checks) {
      const double ratio = c.limit > 0.0 ? c.value / c.limit : (c.pass ? 0.0 : kInf);
      if (!t.metric || ratio > t.ratio || std::isnan(ratio)) {
        t.metric = c.metric;
        t.ratio = std::isnan(ratio) ? kInf : ratio;
      }
    }
  };
  for (const StepRun& run : v.runs) account(run.checks);
  for (const LoadStepRun& run : v.load_steps) account(run.checks);
  for (const RandomRun& run : v.random_runs) account(run.checks);
  return t;
}

bool Less(const SpecMiss& a, const SpecMiss& b) {
  if (a.worst != b.worst) return a.worst < b.worst;
  return a.total < b.total;
}

}  // namespace qlcc::verify
