#include "impairment.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pilcfd::lab {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(what);
  return v;
}

// "20ms", "500us", "0.02s": seconds, 0 .. 10 s.
double duration_s(const std::string& w, const char* key) {
  const std::string allowed = std::string(key) + ": '" + w + "' is not a time of 0 to 10 s (e.g. 20ms, 500us, 0.02s)";
  double scale = 0.0;
  std::string n;
  if (ends_with(w, "us")) scale = 1e-6, n = w.substr(0, w.size() - 2);
  else if (ends_with(w, "ms")) scale = 1e-3, n = w.substr(0, w.size() - 2);
  else if (ends_with(w, "s")) scale = 1.0, n = w.substr(0, w.size() - 1);
  else throw std::invalid_argument(allowed);
  const double v = number(n, allowed) * scale;
  if (v < 0.0 || v > 10.0) throw std::invalid_argument(allowed);
  return v;
}

// "5%": a probability, 0 .. 100 %.
double percent(const std::string& w, const char* key) {
  const std::string allowed = std::string(key) + ": '" + w + "' is not a percentage of 0% to 100%";
  if (!ends_with(w, "%")) throw std::invalid_argument(allowed);
  const double v = number(w.substr(0, w.size() - 1), allowed);
  if (v < 0.0 || v > 100.0) throw std::invalid_argument(allowed);
  return v / 100.0;
}

bool is_percent(const std::vector<std::string>& w, std::size_t i) { return i < w.size() && ends_with(w[i], "%"); }

std::string ms(double s) {
  std::ostringstream o;
  o << s * 1e3 << "ms";
  return o.str();
}
std::string pct(double p) {
  std::ostringstream o;
  o << p * 100.0 << "%";
  return o.str();
}

}  // namespace

LinkSettings parse_settings(const std::vector<std::string>& w) {
  LinkSettings s;
  for (std::size_t i = 0; i < w.size();) {
    const std::string& k = w[i++];
    if (k == "off") {
      if (w.size() != 1) throw std::invalid_argument("off: takes no other words");
    } else if (k == "cut") {
      s.cut = true;
    } else if (k == "delay") {
      if (i >= w.size()) throw std::invalid_argument("delay: needs a time (delay D [J [distribution normal|uniform]])");
      s.delay_s = duration_s(w[i++], "delay");
      if (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i][0]))) s.jitter_s = duration_s(w[i++], "delay jitter");
      if (i < w.size() && w[i] == "distribution") {
        ++i;
        if (i >= w.size() || (w[i] != "normal" && w[i] != "uniform")) {
          throw std::invalid_argument("distribution: '" + (i < w.size() ? w[i] : std::string()) +
                                      "' is not one of normal, uniform");
        }
        s.distribution = w[i++] == "normal" ? JitterDistribution::normal : JitterDistribution::uniform;
      }
    } else if (k == "loss") {
      if (i < w.size() && w[i] == "gemodel") {
        ++i;
        if (!is_percent(w, i)) throw std::invalid_argument("loss gemodel: needs P% [R% [1-H% [1-K%]]]");
        s.loss = LossModel::gilbert_elliott;
        s.ge_p = percent(w[i++], "loss gemodel P");
        s.ge_r = is_percent(w, i) ? percent(w[i++], "loss gemodel R") : 1.0 - s.ge_p;
        if (is_percent(w, i)) s.ge_loss_bad = percent(w[i++], "loss gemodel 1-H");
        if (is_percent(w, i)) s.ge_loss_good = percent(w[i++], "loss gemodel 1-K");
        if (s.ge_r <= 0.0) throw std::invalid_argument("loss gemodel R: must be above 0% (the bad state must end)");
      } else {
        if (i >= w.size()) throw std::invalid_argument("loss: needs P% or gemodel P% [R% [1-H% [1-K%]]]");
        s.loss = LossModel::independent;
        s.loss_p = percent(w[i++], "loss");
      }
    } else {
      throw std::invalid_argument("'" + k + "' is not one of delay, loss, cut, off");
    }
  }
  return s;
}

std::string describe(const LinkSettings& s) {
  std::ostringstream o;
  const char* sep = "";
  if (s.delay_s > 0.0 || s.jitter_s > 0.0) {
    o << "delay " << ms(s.delay_s);
    if (s.jitter_s > 0.0) {
      o << " " << ms(s.jitter_s) << " distribution "
        << (s.distribution == JitterDistribution::normal ? "normal" : "uniform");
    }
    sep = " ";
  }
  if (s.loss == LossModel::independent) {
    o << sep << "loss " << pct(s.loss_p);
    sep = " ";
  } else if (s.loss == LossModel::gilbert_elliott) {
    o << sep << "loss gemodel " << pct(s.ge_p) << " " << pct(s.ge_r) << " " << pct(s.ge_loss_bad) << " "
      << pct(s.ge_loss_good);
    sep = " ";
  }
  if (s.cut) {
    o << sep << "cut";
    sep = " ";
  }
  const std::string text = o.str();
  return text.empty() ? "off" : text;
}

double mean_loss(const LinkSettings& s) {
  if (s.cut) return 1.0;
  switch (s.loss) {
    case LossModel::none: return 0.0;
    case LossModel::independent: return s.loss_p;
    case LossModel::gilbert_elliott: {
      const double bad = s.ge_p / (s.ge_p + s.ge_r);  // stationary share of the bad state
      return bad * s.ge_loss_bad + (1.0 - bad) * s.ge_loss_good;
    }
  }
  return 0.0;
}

void LinkDirection::set(const LinkSettings& s) {
  m_s = s;
  m_bad = false;
}

bool LinkDirection::lost() {
  switch (m_s.loss) {
    case LossModel::none: return false;
    case LossModel::independent: return m_u(m_rng) < m_s.loss_p;
    case LossModel::gilbert_elliott: {
      // The state moves first, then the frame meets it (netem's order).
      if (m_bad) {
        if (m_u(m_rng) < m_s.ge_r) m_bad = false;
      } else if (m_u(m_rng) < m_s.ge_p) {
        m_bad = true;
      }
      return m_u(m_rng) < (m_bad ? m_s.ge_loss_bad : m_s.ge_loss_good);
    }
  }
  return false;
}

std::optional<double> LinkDirection::admit(double now_s) {
  if (m_s.cut) return std::nullopt;
  if (lost()) return std::nullopt;
  double d = m_s.delay_s;
  if (m_s.jitter_s > 0.0) {
    const double x = m_s.distribution == JitterDistribution::normal ? m_n(m_rng)
                                                                    : std::sqrt(3.0) * (2.0 * m_u(m_rng) - 1.0);
    d = std::max(0.0, d + m_s.jitter_s * x);
  }
  const double at = std::max(now_s + d, m_last_delivery_s);
  m_last_delivery_s = at;
  return at;
}

}  // namespace pilcfd::lab
