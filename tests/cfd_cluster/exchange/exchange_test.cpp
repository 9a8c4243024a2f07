// The exchange without DDS or MPI: packing into words and back, the study's
// text files bit for bit, the checks that refuse a RotorSources sample, the
// search cylinder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

#include "exchange/exchange.hpp"

using namespace pilcfd::cfd;

namespace {

Exchange sample_exchange() {
  Exchange x;
  x.sequence = 42;
  x.sim_time_ns = 820'000'000;
  x.advance_ns = 40'000'000;
  x.aircraft_id = 3;
  x.cylinder.hub_m = {0.1, -0.2, 32.2};
  x.cylinder.axis = {0.0, 0.0, 1.0};
  x.cylinder.radius_m = 9.8;
  x.cylinder.half_height_m = 12.9;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 300; ++i)
    x.sources.push_back({{8.0 * U(rng) / 1.5, 8.0 * U(rng) / 1.5, 32.2 + 12.0 * U(rng)}, {1e-5 * U(rng), -2.5e2 * U(rng), -3.1 * U(rng)}});
  for (int i = 0; i < 40; ++i) x.queries.push_back({U(rng) * 30.0, U(rng) * 30.0, 30.0 + U(rng)});
  return x;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const Exchange& a, const Exchange& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.sim_time_ns, b.sim_time_ns);
  EXPECT_EQ(a.advance_ns, b.advance_ns);
  EXPECT_EQ(a.aircraft_id, b.aircraft_id);
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_TRUE(same_bits(a.cylinder.hub_m[d], b.cylinder.hub_m[d]));
    EXPECT_TRUE(same_bits(a.cylinder.axis[d], b.cylinder.axis[d]));
  }
  EXPECT_TRUE(same_bits(a.cylinder.radius_m, b.cylinder.radius_m));
  EXPECT_TRUE(same_bits(a.cylinder.half_height_m, b.cylinder.half_height_m));
  ASSERT_EQ(a.sources.size(), b.sources.size());
  ASSERT_EQ(a.queries.size(), b.queries.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i)
    for (std::size_t d = 0; d < 3; ++d) {
      ASSERT_TRUE(same_bits(a.sources[i].x_m[d], b.sources[i].x_m[d])) << i;
      ASSERT_TRUE(same_bits(a.sources[i].f_N[d], b.sources[i].f_N[d])) << i;
    }
  for (std::size_t i = 0; i < a.queries.size(); ++i)
    for (std::size_t d = 0; d < 3; ++d) ASSERT_TRUE(same_bits(a.queries[i][d], b.queries[i][d])) << i;
}

}  // namespace

TEST(Exchange, WordsAndFilesCarryItBitForBit) {
  const Exchange x = sample_exchange();
  std::vector<std::int64_t> words(kExchangeHeaderWords);
  pack_header(x, words.data());
  std::vector<double> s, q;
  pack_sources(x, s);
  pack_queries(x, q);
  Exchange y;
  unpack_header(words.data(), y);
  EXPECT_EQ(y.sources.size(), x.sources.size());
  unpack_sources(s, y);
  unpack_queries(q, y);
  expect_same(x, y);

  const auto dir = std::filesystem::temp_directory_path() / "pilcfd_exchange_test";
  std::filesystem::create_directories(dir);
  write_exchange_file(exchange_file(dir, x.sequence), x);
  EXPECT_FALSE(std::filesystem::exists(exchange_file(dir, x.sequence).string() + ".tmp"));
  expect_same(x, read_exchange_file(exchange_file(dir, x.sequence)));

  Reply r;
  r.sequence = 42;
  r.status = ReplyStatus::degraded;
  r.cfd_time_ns = 860'000'000;
  r.wall_ns = 12'345'678;
  r.steps = 2;
  r.substeps = 3;
  r.poisson_cycles = 5;
  r.sources_outside_domain = 7;
  r.force_outside_domain_N = 1.0 / 3.0;
  r.reason = "2 query points lie outside the CFD domain";
  r.velocity_mps = {{0.1, -11.7, 1e-9}, {1.0 / 7.0, 2.0, -3.0}};
  write_reply_file(reply_file(dir, 42), r);
  const Reply b = read_reply_file(reply_file(dir, 42));
  EXPECT_EQ(b.sequence, r.sequence);
  EXPECT_EQ(b.status, r.status);
  EXPECT_EQ(b.cfd_time_ns, r.cfd_time_ns);
  EXPECT_EQ(b.wall_ns, r.wall_ns);
  EXPECT_EQ(b.substeps, 3);
  EXPECT_EQ(b.sources_outside_domain, 7);
  EXPECT_TRUE(same_bits(b.force_outside_domain_N, r.force_outside_domain_N));
  EXPECT_EQ(b.reason, r.reason);
  ASSERT_EQ(b.velocity_mps.size(), 2u);
  EXPECT_TRUE(same_bits(b.velocity_mps[1][0], 1.0 / 7.0));
  std::vector<std::int64_t> rw(kReplyHeaderWords);
  pack_reply_header(r, rw.data());
  Reply c;
  unpack_reply_header(rw.data(), c);
  EXPECT_EQ(c.velocity_mps.size(), 2u);
  EXPECT_EQ(c.reason.size(), r.reason.size());
  EXPECT_TRUE(same_bits(c.force_outside_domain_N, r.force_outside_domain_N));
  std::filesystem::remove_all(dir);
}

TEST(Exchange, ChecksRefuseWhatTheCfdCannotRun) {
  const double dt = 0.02;
  Exchange x = sample_exchange();
  EXPECT_FALSE(check_exchange(x, dt)) << *check_exchange(x, dt);
  auto refused = [&](Exchange e, const std::string& says) {
    const auto why = check_exchange(e, dt);
    ASSERT_TRUE(why.has_value()) << says;
    EXPECT_NE(why->find(says), std::string::npos) << *why;
  };
  Exchange e = x;
  e.advance_ns = 30'000'000;  // 1.5 steps
  refused(e, "not a whole number");
  e.advance_ns = 0;
  refused(e, "not a whole number");
  e = x;
  e.advance_ns = 60'000'000;  // 3 steps: fine
  EXPECT_FALSE(check_exchange(e, dt));
  e = x;
  e.sources[17].x_m[2] = x.cylinder.hub_m[2] + x.cylinder.half_height_m + 0.01;
  refused(e, "source point 17 lies outside the search cylinder");
  e = x;
  e.sources[3].f_N[1] = std::nan("");
  refused(e, "source point 3 is not finite");
  e = x;
  e.queries[5][0] = std::numeric_limits<double>::infinity();
  refused(e, "query point 5 is not finite");
  e = x;
  e.cylinder.axis = {0.0, 0.1, 1.0};
  refused(e, "not a unit vector");
  e = x;
  e.cylinder.radius_m = 0.0;
  refused(e, "must be positive");
  e = x;
  e.queries.resize(300'000);
  refused(e, "too many query points");
}

namespace {

// The float32 form of `x` (its points rounded, as RotorSources carries them)
// and the double form the solver got from it when the points travelled as
// doubles.
WireExchange wire_of(const Exchange& x) {
  WireExchange w;
  w.kind = x.kind;
  w.sequence = x.sequence;
  w.sim_time_ns = x.sim_time_ns;
  w.advance_ns = x.advance_ns;
  w.aircraft_id = x.aircraft_id;
  w.cylinder = x.cylinder;
  for (const SourcePoint& p : x.sources)
    for (const auto* v : {&p.x_m, &p.f_N})
      for (double c : *v) w.sources.push_back(static_cast<float>(c));
  for (const auto& q : x.queries)
    for (double c : q) w.queries.push_back(static_cast<float>(c));
  return w;
}
Exchange widened(const WireExchange& w) {
  Exchange x;
  std::vector<std::int64_t> words(kExchangeHeaderWords);
  pack_header(w, words.data());
  unpack_header(words.data(), x);
  widen_points(w.sources, w.queries, x);
  return x;
}

}  // namespace

// The intercommunicator's float32 form: the same header words, the same
// checks with the same messages, and widened back exactly the values the
// double form carried (so the solver's input, and every coupled flight, is
// unchanged); velocities narrowed as FlowSamples' float32 rounds them.
TEST(Exchange, Float32FormPacksAndChecksAsTheDoubleForm) {
  const double dt = 0.02;
  const WireExchange w = wire_of(sample_exchange());
  ASSERT_EQ(w.source_count(), 300u);
  ASSERT_EQ(w.query_count(), 40u);
  const Exchange x = widened(w);
  std::vector<std::int64_t> a(kExchangeHeaderWords), b(kExchangeHeaderWords);
  pack_header(w, a.data());
  pack_header(x, b.data());
  EXPECT_EQ(a, b);
  ASSERT_EQ(x.sources.size(), 300u);
  for (std::size_t i = 0; i < 300; ++i)
    for (std::size_t d = 0; d < 3; ++d) {
      ASSERT_TRUE(same_bits(x.sources[i].x_m[d], static_cast<double>(w.sources[6 * i + d])));
      ASSERT_TRUE(same_bits(x.sources[i].f_N[d], static_cast<double>(w.sources[6 * i + 3 + d])));
    }
  for (std::size_t i = 0; i < 40; ++i)
    for (std::size_t d = 0; d < 3; ++d) ASSERT_TRUE(same_bits(x.queries[i][d], static_cast<double>(w.queries[3 * i + d])));
  EXPECT_FALSE(check_exchange(w, dt));
  // Each refusal of ChecksRefuseWhatTheCfdCannotRun, on both forms.
  auto same_refusal = [&](WireExchange e, const std::string& says) {
    const auto from_wire = check_exchange(e, dt);
    const auto from_double = check_exchange(widened(e), dt);
    ASSERT_TRUE(from_wire.has_value()) << says;
    ASSERT_TRUE(from_double.has_value()) << says;
    EXPECT_EQ(*from_wire, *from_double);
    EXPECT_NE(from_wire->find(says), std::string::npos) << *from_wire;
  };
  WireExchange e = w;
  e.advance_ns = 30'000'000;
  same_refusal(e, "not a whole number");
  e = w;
  e.sources[6 * 17 + 2] = static_cast<float>(w.cylinder.hub_m[2] + w.cylinder.half_height_m + 0.01);
  same_refusal(e, "source point 17 lies outside the search cylinder");
  // At the radius: inside the 1 mm tolerance on both forms, and 3 mm out
  // refused by both with the same message.
  e = w;
  e.sources[6 * 21 + 0] = static_cast<float>(w.cylinder.hub_m[0] + w.cylinder.radius_m + 0.0005);
  e.sources[6 * 21 + 1] = static_cast<float>(w.cylinder.hub_m[1]);
  EXPECT_FALSE(check_exchange(e, dt));
  EXPECT_FALSE(check_exchange(widened(e), dt));
  e.sources[6 * 21 + 0] = static_cast<float>(w.cylinder.hub_m[0] + w.cylinder.radius_m + 0.003);
  same_refusal(e, "source point 21 lies outside the search cylinder");
  e = w;
  e.sources[6 * 3 + 0] = std::numeric_limits<float>::infinity();
  same_refusal(e, "source point 3 is not finite");
  e = w;
  e.sources[6 * 3 + 4] = std::nanf("");
  same_refusal(e, "source point 3 is not finite");
  e = w;
  e.queries[3 * 5] = std::numeric_limits<float>::infinity();
  same_refusal(e, "query point 5 is not finite");
  e = w;
  e.cylinder.axis = {0.0, 0.1, 1.0};
  same_refusal(e, "not a unit vector");
  e = w;
  e.queries.resize(3 * 300'000);
  // Too many points: the float32 form's check says so; the double form's
  // header with that count is refused by unpack_header before anything is
  // sized, so there is no double form to compare.
  {
    const auto from_wire = check_exchange(e, dt);
    ASSERT_TRUE(from_wire.has_value());
    EXPECT_NE(from_wire->find("too many query points"), std::string::npos) << *from_wire;
    EXPECT_THROW(widened(e), std::runtime_error);
  }
  // Arrays that do not match the header's counts are refused, not read past.
  Exchange short_of = x;
  EXPECT_THROW(widen_points(std::vector<float>(6 * 299), w.queries, short_of), std::invalid_argument);

  const std::vector<std::array<double, 3>> v = {{1.0 / 7.0, -2.5, 1e-40}, {3.0e38, 0.1, -0.0}};
  std::vector<float> n;
  narrow_velocities(v, n);
  ASSERT_EQ(n.size(), 6u);
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t d = 0; d < 3; ++d) EXPECT_EQ(n[3 * i + d], static_cast<float>(v[i][d]));
  EXPECT_TRUE(std::signbit(n[5]));
}

TEST(Cylinder, ContainsAndBoundsFollowTheAxis) {
  SearchCylinder c;
  c.hub_m = {1.0, 2.0, 3.0};
  const double s = std::sqrt(0.5);
  c.axis = {s, 0.0, s};  // tilted 45 deg about y
  c.radius_m = 2.0;
  c.half_height_m = 1.0;
  EXPECT_TRUE(c.contains({1.0 + 0.9 * s, 2.0, 3.0 + 0.9 * s}));   // on the axis, 0.9 along
  EXPECT_FALSE(c.contains({1.0 + 1.1 * s, 2.0, 3.0 + 1.1 * s}));  // 1.1 along
  EXPECT_TRUE(c.contains({1.0, 3.9, 3.0}));                        // 1.9 off the axis
  EXPECT_FALSE(c.contains({1.0, 4.1, 3.0}));
  EXPECT_TRUE(c.contains({1.0, 4.1, 3.0}, 0.2));
  std::array<double, 3> lo{}, hi{};
  c.bounds(lo, hi);
  EXPECT_NEAR(hi[0] - 1.0, 1.0 * s + 2.0 * s, 1e-12);
  EXPECT_NEAR(hi[1] - 2.0, 2.0, 1e-12);
  // Random points inside lie in the bounds.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-5.0, 5.0);
  int inside = 0;
  for (int q = 0; q < 20000; ++q) {
    const std::array<double, 3> p{1.0 + U(rng), 2.0 + U(rng), 3.0 + U(rng)};
    if (!c.contains(p)) continue;
    ++inside;
    for (std::size_t d = 0; d < 3; ++d) {
      EXPECT_GE(p[d], lo[d]);
      EXPECT_LE(p[d], hi[d]);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_TRUE(c.meets_box({2.5, 0.0, 0.0}, {10.0, 10.0, 10.0}));
  EXPECT_FALSE(c.meets_box({5.0, 0.0, 0.0}, {10.0, 10.0, 10.0}));
}

// Regressions of pilcfd_exchange_fuzz's findings: a header or file whose
// counts are negative or huge made the decoder size its vectors from them
// (a 0x300000000000-byte allocation: ASan's allocation-size-too-big); an
// aircraft id above 32 bits was truncated silently. Each is now refused
// with std::runtime_error, naming what is wrong, before any allocation.
TEST(Exchange, MalformedCountsAreRefusedBeforeAnyAllocation) {
  const Exchange x = sample_exchange();
  std::vector<std::int64_t> good(kExchangeHeaderWords);
  pack_header(x, good.data());
  auto refused = [&](std::size_t word, std::int64_t value, const std::string& says) {
    std::vector<std::int64_t> w = good;
    w[word] = value;
    Exchange y;
    try {
      unpack_header(w.data(), y);
      ADD_FAILURE() << "word " << word << " = " << value << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_TRUE(y.sources.empty() && y.queries.empty());
  };
  refused(5, -1, "source count -1");
  refused(5, 0x100000000000LL, "source count");
  refused(5, static_cast<std::int64_t>(kMaxExchangeSources) + 1, "outside [0, 2000000]");
  refused(6, -7, "query count -7");
  refused(6, static_cast<std::int64_t>(kMaxExchangeQueries) + 1, "query count");
  refused(4, 1LL << 32, "aircraft id");
  refused(0, 3, "kind 3");
  // The largest counts allowed still decode.
  std::vector<std::int64_t> w = good;
  w[6] = static_cast<std::int64_t>(kMaxExchangeQueries);
  Exchange y;
  unpack_header(w.data(), y);
  EXPECT_EQ(y.queries.size(), kMaxExchangeQueries);

  std::vector<std::int64_t> rw(kReplyHeaderWords, 0);
  rw[7] = -2;
  Reply r;
  EXPECT_THROW(unpack_reply_header(rw.data(), r), std::runtime_error);
  rw[7] = 1;
  rw[8] = 1LL << 40;  // reason length
  EXPECT_THROW(unpack_reply_header(rw.data(), r), std::runtime_error);
  rw[8] = 0;
  rw[1] = 3;  // status
  EXPECT_THROW(unpack_reply_header(rw.data(), r), std::runtime_error);

  const auto dir = std::filesystem::temp_directory_path() / "pilcfd_exchange_counts_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "x.txt";
  for (const char* count : {"-1", "1e18", "2.5", "2000001"}) {
    std::ofstream(f) << "kind 1\nsequence 1\nsim_time_ns 0\nadvance_ns 20000000\naircraft_id 0\nhub_m 0 0 0\n"
                        "axis 0 0 1\nradius_m 1\nhalf_height_m 1\nsources " << count << "\n";
    try {
      (void)read_exchange_file(f);
      ADD_FAILURE() << "sources " << count << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("'sources' must be a whole number in [0, 2000000]"), std::string::npos)
          << e.what();
    }
  }
  // A count the file does not hold fails at its end.
  std::ofstream(f) << "kind 1\nsequence 1\nsim_time_ns 0\nadvance_ns 20000000\naircraft_id 0\nhub_m 0 0 0\n"
                      "axis 0 0 1\nradius_m 1\nhalf_height_m 1\nsources 1999999\n0 0 0 0 0 -1\n";
  try {
    (void)read_exchange_file(f);
    ADD_FAILURE() << "a file short of its count was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unexpected end of file"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
