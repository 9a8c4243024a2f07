// The CFD side of a coupled case: read from [coupling] and the aircraft
// data, and refused at start-up, with file, key and range, when it has a
// [sources] section, an exchange interval that is not a whole number of CFD
// steps, or a grid that cannot hold the rotor.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/case_config.hpp"
#include "case_files.hpp"
#include "pilcfd/common/config.hpp"

using namespace pilcfd::cfd;
using pilcfd::config::ConfigError;

namespace {

std::string base_case() {
  std::ifstream in(PILCFD_SOURCE_DIR "/scenarios/test/coupled_hover_smoke.toml");
  std::stringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  const std::string rel = "\"../../data/uh60a\"";
  t.replace(t.find(rel), rel.size(), "\"" PILCFD_SOURCE_DIR "/data/uh60a\"");
  return t;
}

std::string with(std::string t, const std::string& from, const std::string& to) {
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

}  // namespace

using pilcfd::cfd::test::refusal;
using pilcfd::cfd::test::write_case;

TEST(CoupledCase, ReadsTheExchangeAndTheRotor) {
  const CaseConfig c = load_case(write_case("coupled_ok", base_case()));
  ASSERT_TRUE(c.coupling.enabled);
  EXPECT_EQ(c.coupling.mode, "full");
  EXPECT_NEAR(c.coupling.exchange_s, 0.04, 1e-15);
  EXPECT_EQ(c.coupling.steps_per_exchange, 1);
  EXPECT_NEAR(c.coupling.timeout_s, 5.0, 0.0);
  // The hub: CG 100 ft up, hub_wl 315.0 - cg_wl 248.2 in above it; R 26.83 ft.
  EXPECT_NEAR(c.coupling.hub_m[2], 0.3048 * 100.0 + 0.0254 * (315.0 - 248.2), 1e-12);
  EXPECT_NEAR(c.coupling.radius_m, 26.83 * 0.3048, 1e-12);
  EXPECT_NEAR(c.coupling.reach_m, 2.63 * 16.0 * 0.3048, 1e-12);
  EXPECT_EQ(c.coupling.n_psi * c.coupling.n_r * c.coupling.planes, 10080);
  EXPECT_EQ(c.source_kind, SourceKind::none);
  // Two CFD steps per exchange is fine too.
  const CaseConfig d = load_case(write_case("coupled_two", with(base_case(), "exchange_every_steps = 4", "exchange_every_steps = 8")));
  EXPECT_EQ(d.coupling.steps_per_exchange, 2);
  // The start given as the hub's height above the ground in radii.
  const CaseConfig g = load_case(write_case("coupled_ige", with(with(base_case(), "height_ft = 100.0", "rotor_height_over_R = 3.5"),
                                                                "[environment]\n", "[environment]\nground_altitude_ft = 10.0\n")));
  EXPECT_NEAR(g.coupling.hub_m[2], 0.3048 * (10.0 + 3.5 * 26.83), 1e-12);
  // mode = "none": a standalone case, which uses neither [coupling] nor the flight's sections.
  const auto none = refusal("coupled_none", with(base_case(), "mode = \"full\"", "mode = \"none\""));
  EXPECT_NE(none.find("standalone CFD case"), std::string::npos) << none;
}

TEST(CoupledCase, OneWayScenarioRefused) {
  // A one-way flight uses a database made beforehand; the CFD is not in its loop.
  const auto m = refusal("coupled_oneway", with(base_case(), "mode = \"full\"", "mode = \"oneway\""));
  EXPECT_NE(m.find("coupling.mode"), std::string::npos) << m;
  EXPECT_NE(m.find("coupling.airwake_case"), std::string::npos) << m;
}

TEST(CoupledCase, SourcesSectionRefused) {
  const auto m = refusal("coupled_sources", base_case() + "\n[sources]\nkind = \"none\"\n");
  EXPECT_NE(m.find(": sources: not used by a scenario of coupling.mode = \"full\""), std::string::npos) << m;
  EXPECT_NE(m.find("takes its sources from the flight model"), std::string::npos) << m;
}

TEST(CoupledCase, ExchangeNotAWholeNumberOfStepsRefused) {
  const auto m = refusal("coupled_exchange", with(base_case(), "exchange_every_steps = 4", "exchange_every_steps = 6"));
  EXPECT_NE(m.find("coupling.exchange_every_steps"), std::string::npos) << m;
  EXPECT_NE(m.find("not a whole number of CFD steps"), std::string::npos) << m;
  const auto n = refusal("coupled_exchange_short", with(base_case(), "exchange_every_steps = 4", "exchange_every_steps = 2"));
  EXPECT_NE(n.find("coupling.exchange_every_steps"), std::string::npos) << n;
}

TEST(CoupledCase, GridThatCannotHoldTheRotorRefused) {
  // Domain too small for the disk and its Gaussian reach.
  const auto m = refusal("coupled_small", with(base_case(), "domain_max_ft = [150.0, 150.0, 250.0]", "domain_max_ft = [60.0, 150.0, 250.0]"));
  EXPECT_NE(m.find("cfd.grid.domain_min_ft"), std::string::npos) << m;
  EXPECT_NE(m.find("on x"), std::string::npos) << m;
  // The rotor starting above the domain.
  const auto h = refusal("coupled_high", with(base_case(), "height_ft = 100.0", "height_ft = 400.0"));
  EXPECT_NE(h.find("on z"), std::string::npos) << h;
  // Too coarse a grid at the hub.
  const auto g = refusal("coupled_coarse", with(with(base_case(), "core_spacing_ft = 8.0", "core_spacing_ft = 10.0"), "gaussian_eps_ft = 16.0",
                                        "gaussian_eps_ft = 40.0"));
  EXPECT_NE(g.find("cfd.grid.core_spacing_ft"), std::string::npos) << g;
  // Gaussian planes too far apart for the grid.
  const auto p = refusal("coupled_planes", with(base_case(), "gaussian_planes = 21", "gaussian_planes = 9"));
  EXPECT_NE(p.find("coupling.gaussian_planes"), std::string::npos) << p;
}

// One atmosphere: the CFD's air is the flight model's ISA air at the CG's
// start altitude (docs/scenario-cfd.md); a density of its own is refused.
TEST(CoupledCase, TheAirIsTheFlightModelsAtTheStart) {
  const CaseConfig c = load_case(write_case("coupled_high_field", with(base_case(), "[environment]\n", "[environment]\naltitude_ft = 4000.0\n")));
  EXPECT_NEAR(c.coupling.cg_altitude_m, 0.3048 * 4100.0, 1e-9);
  EXPECT_NEAR(c.flow.density_kgpm3, 1.0846, 5e-4);  // ISA at 4,100 ft
  const auto r = refusal("coupled_density", with(base_case(), "[environment]\n", "[environment]\ndensity_kgpm3 = 1.225\n"));
  EXPECT_NE(r.find("environment.density_kgpm3"), std::string::npos) << r;
}
