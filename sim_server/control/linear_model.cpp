#include "linear_model.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace pilcfd::control {

AeroModel aero_model_from(const LinearModel& m, const MassProperties& mp, double g_mps2) {
  AeroModel aero;
  aero.x_trim = m.x_trim;
  aero.u_trim_pct = m.u_trim_pct;
  State rigid0 = rigid_body_derivative(m.x_trim, mp, g_mps2);
  aero.alpha0 = -rigid0.head<6>();
  // d(rigid)/dx by central differences (the terms are smooth and cheap).
  Eigen::Matrix<double, 6, 9> jrigid;
  for (int j = 0; j < 9; ++j) {
    double h = (j >= PHI) ? 1e-6 : 1e-5;
    State xp = m.x_trim;
    State xm = m.x_trim;
    xp[j] += h;
    xm[j] -= h;
    jrigid.col(j) = (rigid_body_derivative(xp, mp, g_mps2).head<6>() -
                     rigid_body_derivative(xm, mp, g_mps2).head<6>()) / (2.0 * h);
  }
  aero.ax = m.a.topRows<6>() - jrigid;
  aero.bu = m.b.topRows<6>();
  return aero;
}

LinearSchedule::LinearSchedule(std::vector<LinearModel> models) : m_models(std::move(models)) {
  if (m_models.empty()) {
    throw std::invalid_argument("LinearSchedule: no models");
  }
  std::sort(m_models.begin(), m_models.end(),
            [](const LinearModel& a, const LinearModel& b) { return a.speed_kt < b.speed_kt; });
  for (std::size_t i = 1; i < m_models.size(); ++i) {
    if (m_models[i].speed_kt == m_models[i - 1].speed_kt) {
      throw std::invalid_argument("LinearSchedule: two models at " + std::to_string(m_models[i].speed_kt) + " kt");
    }
  }
}

LinearModel LinearSchedule::at(double speed_kt) const {
  if (speed_kt <= m_models.front().speed_kt) {
    return m_models.front();
  }
  if (speed_kt >= m_models.back().speed_kt) {
    return m_models.back();
  }
  auto hi = std::upper_bound(m_models.begin(), m_models.end(), speed_kt,
                             [](double s, const LinearModel& m) { return s < m.speed_kt; });
  const LinearModel& b = *hi;
  const LinearModel& a = *(hi - 1);
  double t = (speed_kt - a.speed_kt) / (b.speed_kt - a.speed_kt);
  LinearModel m;
  m.speed_kt = speed_kt;
  m.x_trim = (1 - t) * a.x_trim + t * b.x_trim;
  m.u_trim_pct = (1 - t) * a.u_trim_pct + t * b.u_trim_pct;
  m.a = (1 - t) * a.a + t * b.a;
  m.b = (1 - t) * a.b + t * b.b;
  return m;
}

namespace {

template <int R, int C>
Eigen::Matrix<double, R, C> matrix_from(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != R) {
    throw std::runtime_error(what + ": expected " + std::to_string(R) + " rows");
  }
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r) {
    const auto& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != C) {
      throw std::runtime_error(what + ": row " + std::to_string(r) + " must have " + std::to_string(C) + " numbers");
    }
    for (int c = 0; c < C; ++c) {
      m(r, c) = row[static_cast<std::size_t>(c)].get<double>();
    }
  }
  return m;
}

}  // namespace

LinearSchedule LinearSchedule::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw std::runtime_error(file.string() + ": cannot open linear-model schedule");
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  std::vector<LinearModel> models;
  const auto& list = doc.at("models");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& e = list[i];
    std::string where = file.string() + ": models[" + std::to_string(i) + "]";
    try {
      LinearModel m;
      m.speed_kt = e.at("speed_kt").get<double>();
      // trim_state is written as one row of 9; the trim controls are the
      // trim's controls_pct object.
      m.x_trim = matrix_from<1, 9>(e.at("trim_state"), where + ".trim_state").transpose();
      const auto& c = e.at("trim").at("controls_pct");
      m.u_trim_pct << c.at("lateral").get<double>(), c.at("longitudinal").get<double>(),
          c.at("collective").get<double>(), c.at("pedal").get<double>();
      m.a = matrix_from<9, 9>(e.at("A"), where + ".A");
      m.b = matrix_from<9, 4>(e.at("B"), where + ".B");
      models.push_back(m);
    } catch (const nlohmann::json::exception& ex) {
      throw std::runtime_error(where + ": " + ex.what());
    }
  }
  return LinearSchedule(std::move(models));
}

}  // namespace pilcfd::control
