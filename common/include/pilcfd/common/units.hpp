#pragma once
// Unit conversions used at the edges (data files in US units, image-generator
// protocols, reports). Everything inside the libraries is SI. Exact factors
// from NIST SP 811 where exact ones exist.

namespace pilcfd::units {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double g0_mps2 = 9.80665;             // standard gravity

inline constexpr double m_per_ft = 0.3048;             // exact
inline constexpr double m_per_in = 0.0254;             // exact
inline constexpr double mps_per_kt = 1852.0 / 3600.0;  // exact
inline constexpr double mps_per_fpm = m_per_ft / 60.0;
inline constexpr double N_per_lbf = 4.4482216152605;   // exact
inline constexpr double kg_per_lbm = 0.45359237;       // exact
inline constexpr double kg_per_slug = N_per_lbf / m_per_ft;
inline constexpr double kgm2_per_slugft2 = kg_per_slug * m_per_ft * m_per_ft;
inline constexpr double Nm_per_ftlbf = N_per_lbf * m_per_ft;
inline constexpr double W_per_hp = 745.69987158227022; // mechanical horsepower, 550 ft lbf/s
inline constexpr double rad_per_deg = pi / 180.0;
inline constexpr double deg_per_rad = 180.0 / pi;

constexpr double deg_to_rad(double deg) { return deg * rad_per_deg; }
constexpr double rad_to_deg(double rad) { return rad * deg_per_rad; }
constexpr double ft_to_m(double ft) { return ft * m_per_ft; }
constexpr double m_to_ft(double m) { return m / m_per_ft; }
constexpr double kt_to_mps(double kt) { return kt * mps_per_kt; }
constexpr double mps_to_kt(double mps) { return mps / mps_per_kt; }
constexpr double lbf_to_N(double lbf) { return lbf * N_per_lbf; }
constexpr double N_to_lbf(double n) { return n / N_per_lbf; }
constexpr double W_to_hp(double w) { return w / W_per_hp; }

}  // namespace pilcfd::units
