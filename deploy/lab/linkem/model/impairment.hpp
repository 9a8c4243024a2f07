#pragma once
// A link's impairment, as plain logic: what pilcfd-linkem does to each
// Ethernet frame of one direction (linkem.cpp moves the frames).
//
// Settings are the words `netns.sh netem HOST ...` takes, a subset of tc
// netem's:
//   delay D [J [distribution normal|uniform]]   D, J: 20ms, 500us, 0.02s
//   loss P%                                      independent (Bernoulli) per frame
//   loss gemodel P% [R% [1-H% [1-K%]]]           Gilbert-Elliott, netem's meaning:
//                                                P good->bad, R bad->good (default 100 - P),
//                                                1-H loss in bad (default 100%), 1-K loss in good (default 0)
//   cut                                          drop every frame
//   off                                          none of the above (also: no words)
// Delay: D + J * X per frame, X standard normal (the default) or uniform on
// [-sqrt(3), sqrt(3)] (so J is the standard deviation either way), never
// below 0; frames keep their order (a frame is never delivered before the
// one ahead of it, as netem with a rate or a pfifo child does), so the
// spread of closely spaced frames is narrower than J.
// No clock here: the caller gives the arrival time.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace pilcfd::lab {

enum class JitterDistribution { normal, uniform };
enum class LossModel { none, independent, gilbert_elliott };

struct LinkSettings {
  double delay_s = 0.0;
  double jitter_s = 0.0;
  JitterDistribution distribution = JitterDistribution::normal;
  LossModel loss = LossModel::none;
  double loss_p = 0.0;             // independent: per frame
  double ge_p = 0.0, ge_r = 1.0;   // Gilbert-Elliott transitions per frame
  double ge_loss_bad = 1.0;        // 1 - h
  double ge_loss_good = 0.0;       // 1 - k
  bool cut = false;
};

// Throws std::invalid_argument naming the word and what is allowed.
LinkSettings parse_settings(const std::vector<std::string>& words);
// The settings in the same words (what the emulator reports it applied).
std::string describe(const LinkSettings& s);
// The long-run loss fraction the settings give (Gilbert-Elliott: the
// stationary mix of its two states).
double mean_loss(const LinkSettings& s);

class LinkDirection {
 public:
  explicit LinkDirection(std::uint64_t seed) : m_rng(seed) {}
  // New settings from now on; frames already queued keep their times. The
  // Gilbert-Elliott state starts good.
  void set(const LinkSettings& s);
  const LinkSettings& settings() const { return m_s; }
  // A frame arriving at `now_s`: dropped (nullopt) or its delivery time.
  std::optional<double> admit(double now_s);

 private:
  bool lost();
  LinkSettings m_s;
  std::mt19937_64 m_rng;
  std::uniform_real_distribution<double> m_u{0.0, 1.0};
  std::normal_distribution<double> m_n{0.0, 1.0};
  bool m_bad = false;
  double m_last_delivery_s = -1e300;
};

}  // namespace pilcfd::lab
