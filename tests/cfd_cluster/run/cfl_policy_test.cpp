// The CFL policy of a solver run: one step at or below cfl_max (and for a
// NaN CFL), a refusal naming the cell and the setting with cfl_action =
// "refuse", ceil(CFL / cfl_max) substeps with "substep", and a refusal past
// max_substeps (a flow that has run away is not substepped on).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "run/cfl_policy.hpp"

using namespace pilcfd::cfd;

namespace {

CaseConfig limits(bool substep) {
  CaseConfig c;
  c.file = "case.toml";
  c.cfl_max = 0.8;
  c.cfl_substep = substep;
  c.max_substeps = 4;
  return c;
}

std::string refusal(const CflPolicy& p, double cfl) {
  try {
    p.substeps(cfl, {1.0, 2.0, 3.0}, 12, 0.48);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(CflPolicy, OneStepAtOrBelowTheLimit) {
  for (bool substep : {false, true}) {
    const CflPolicy p(limits(substep));
    EXPECT_EQ(p.substeps(0.0, {}, 0, 0.0), 1);
    EXPECT_EQ(p.substeps(0.8, {}, 0, 0.0), 1);
    EXPECT_EQ(p.substeps(std::nan(""), {}, 0, 0.0), 1);
  }
}

TEST(CflPolicy, RefuseNamesTheCellAndTheSetting) {
  const std::string why = refusal(CflPolicy(limits(false)), 0.9);
  EXPECT_NE(why.find("exceeds cfl_max"), std::string::npos) << why;
  EXPECT_NE(why.find("at step 12"), std::string::npos) << why;
  EXPECT_NE(why.find("(1.000000, 2.000000, 3.000000) m"), std::string::npos) << why;
  EXPECT_NE(why.find("cfl_action = \"substep\""), std::string::npos) << why;
}

TEST(CflPolicy, SubstepsCutTheStepUpToMaxSubsteps) {
  const CflPolicy p(limits(true));
  EXPECT_EQ(p.substeps(0.81, {}, 0, 0.0), 2);
  EXPECT_EQ(p.substeps(1.5, {}, 0, 0.0), 2);
  EXPECT_EQ(p.substeps(2.0, {}, 0, 0.0), 3);
  EXPECT_EQ(p.substeps(3.0, {}, 0, 0.0), 4);
  const std::string why = refusal(p, 3.3);
  EXPECT_EQ(why.rfind("case.toml: CFL", 0), 0u) << why;
  EXPECT_NE(why.find("would need 5 substeps"), std::string::npos) << why;
  EXPECT_NE(why.find("max_substeps = 4"), std::string::npos) << why;
  EXPECT_NE(why.find("(t = 0.480000 s)"), std::string::npos) << why;
}
