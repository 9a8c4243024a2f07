// The exchange logic of the flight model's side (RotorCoupling): what a
// request carries, which replies are taken or refused, and when the rotor
// flies on the CFD or falls back to its own inflow.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coupling/rotor_coupling.hpp"
#include "fdm/trim/trim.hpp"
#include "pilcfd/common/units.hpp"
#include "test_support.hpp"

using namespace pilcfd;
using namespace pilcfd::coupling;

namespace {

struct Fixture {
  fdm::Model model{fdm::test::uh60a()};
  fdm::TrimResult trim = fdm::Trimmer(model).solve(fdm::FlightCondition{});
  scenario::CouplingSettings settings = [] {
    scenario::CouplingSettings s;
    s.mode = scenario::CouplingMode::full;
    return s;
  }();
  RotorCoupling c{settings, Vec3::Zero(), model.config(), model.main_rotor(), 0.01};
  fdm::Diagnostics diag() {
    fdm::ModelInputs in = trim.inputs;
    in.want_segments = true;
    fdm::Diagnostics d;
    model.derivative(trim.state, in, &d);
    return d;
  }
  std::vector<Vec3> downwash(double w) const {
    return std::vector<Vec3>(c.inflow().expected_count(), Vec3(0.0, 0.0, -w));
  }
};

}  // namespace

TEST(RotorCoupling, RequestCarriesTheDiskAndQueriesInsideItsCylinder) {
  Fixture f;
  ASSERT_TRUE(f.trim.converged);
  f.c.prefill(f.model, f.trim.state, f.trim.inputs);
  const ExchangeRequest r = f.c.request(f.trim.state, f.diag(), 0.0);
  EXPECT_EQ(r.sources.size(), 10080u);
  EXPECT_EQ(r.queries.size(), 480u + k_control_points);
  EXPECT_NEAR(r.advance_s, 0.02, 1e-15);
  // The prefilled disk carries the trimmed rotor: about the weight, down on the air.
  Vec3 total = Vec3::Zero();
  for (const auto& s : r.sources) total += s.force_cfd_N;
  const double weight = f.model.config().gross_weight_N;
  EXPECT_NEAR(-total.z(), weight, 0.05 * weight);
  EXPECT_LT(std::hypot(total.x(), total.y()), 0.1 * weight);
  // Every point lies in the cylinder the request announces.
  auto inside = [&](const Vec3& p) {
    const Vec3 d = p - r.hub_cfd_m;
    const double a = d.dot(r.normal_cfd);
    return std::abs(a) <= r.search_half_height_m && (d - a * r.normal_cfd).norm() <= r.search_radius_m;
  };
  for (const auto& s : r.sources) ASSERT_TRUE(inside(s.position_cfd_m));
  for (const auto& q : r.queries) ASSERT_TRUE(inside(q));
  // The cylinder is tight: the rotor radius (plus the tail at about 1.2 R) and the Gaussian reach.
  const double R = f.model.config().main_rotor.radius_m;
  EXPECT_LT(r.search_radius_m, 1.4 * R);
  EXPECT_GT(r.search_half_height_m, 2.63 * 2.4384);
  EXPECT_LT(r.search_half_height_m, 2.63 * 2.4384 + 3.5);
}

TEST(RotorCoupling, TakesOnlyTheReplyToAnOutstandingRequestAtItsTime) {
  Fixture f;
  f.c.prefill(f.model, f.trim.state, f.trim.inputs);
  const fdm::Diagnostics d = f.diag();
  ExchangeRequest r0 = f.c.request(f.trim.state, d, 0.0);
  f.c.sent(1, r0);
  std::string why;
  // Wrong sequence.
  EXPECT_FALSE(f.c.receive(7, 0.02, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), &why));
  EXPECT_NE(why.find("no outstanding request"), std::string::npos) << why;
  // A CFD time later than the request asked for (0.02 s).
  EXPECT_FALSE(f.c.receive(1, 0.04, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), &why));
  EXPECT_NE(why.find("CFD time"), std::string::npos) << why;
  // Wrong count.
  std::vector<Vec3> short_reply = f.downwash(12.0);
  short_reply.resize(100);
  EXPECT_FALSE(f.c.receive(1, 0.02, RotorCoupling::ReplyStatus::ok, short_reply, &why));
  EXPECT_NE(why.find("carries 100 velocities"), std::string::npos) << why;
  // CFD failed the step.
  EXPECT_FALSE(f.c.receive(1, 0.02, RotorCoupling::ReplyStatus::failed, f.downwash(12.0), &why));
  EXPECT_EQ(f.c.figures().rejected, 4u);
  // While refused, the rotor stays on its own inflow.
  EXPECT_EQ(f.c.inflow_for(0.02, false), nullptr);
  // The right one.
  EXPECT_TRUE(f.c.receive(1, 0.02, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), &why));
  EXPECT_NEAR(f.c.disk_downwash_mps(), 12.0 * r0.normal_cfd.z(), 1e-9);
  EXPECT_NE(f.c.inflow_for(0.02, false), nullptr);
  EXPECT_TRUE(f.c.newest_answered());
  // The same again is stale now.
  EXPECT_FALSE(f.c.receive(1, 0.02, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), &why));
}

TEST(RotorCoupling, FallsBackPastTheStalenessLimitAndReturnsWhenTheCfdCatchesUp) {
  Fixture f;
  f.c.prefill(f.model, f.trim.state, f.trim.inputs);
  const fdm::Diagnostics d = f.diag();
  EXPECT_EQ(f.c.inflow_for(0.0, false), nullptr);  // nothing yet: not a fallback
  EXPECT_EQ(f.c.figures().fallbacks, 0u);
  std::uint64_t seq = 0;
  for (int k = 0; k < 12; ++k) {
    f.c.sent(++seq, f.c.request(f.trim.state, d, 0.02 * k));
  }
  // The reply to the first request only: its flow is at 0.02 s.
  ASSERT_TRUE(f.c.receive(1, 0.02, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), nullptr));
  EXPECT_NE(f.c.inflow_for(0.10, false), nullptr);  // 0.08 s old: within 0.1 s
  EXPECT_NEAR(f.c.staleness_s(0.10), 0.08, 1e-12);
  EXPECT_EQ(f.c.inflow_for(0.13, false), nullptr);  // 0.11 s old
  EXPECT_EQ(f.c.figures().fallbacks, 1u);
  // The CFD catches up: the reply to request 10 (flow at 0.20 s).
  ASSERT_TRUE(f.c.receive(10, 0.20, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), nullptr));
  EXPECT_NE(f.c.inflow_for(0.21, false), nullptr);
  // A CFD behind real time answers request 12 (asked for 0.24 s) with the
  // flow at 0.22 s: taken, and its staleness says how old it is; a reply no
  // newer than the flow in use is not.
  ASSERT_TRUE(f.c.receive(12, 0.22, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), nullptr));
  EXPECT_NEAR(f.c.staleness_s(0.24), 0.02, 1e-12);
  // A degraded reply (the CFD folded that exchange into a later one) is
  // passed over: not a refusal, the rotor stays on the last good flow.
  f.c.sent(++seq, f.c.request(f.trim.state, d, 0.24));
  EXPECT_FALSE(f.c.receive(seq, 0.26, RotorCoupling::ReplyStatus::degraded, f.downwash(12.0), nullptr));
  EXPECT_EQ(f.c.figures().degraded, 1u);
  EXPECT_EQ(f.c.figures().rejected, 0u);
  EXPECT_NE(f.c.inflow_for(0.25, false), nullptr);
  // Older replies are no longer wanted.
  EXPECT_FALSE(f.c.receive(5, 0.10, RotorCoupling::ReplyStatus::ok, f.downwash(12.0), nullptr));
  // Silence past the timeout is the executable's verdict: the rotor leaves the CFD.
  EXPECT_EQ(f.c.inflow_for(0.22, true), nullptr);
  EXPECT_EQ(f.c.figures().fallbacks, 2u);  // staleness; then the refused reply and the silence in one switch
  EXPECT_NEAR(f.c.figures().max_staleness_s, 0.08, 1e-12);
  EXPECT_GE(f.c.figures().events.size(), 5u);
}
