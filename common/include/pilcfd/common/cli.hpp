#pragma once
// Command-line parsing, the same way in every pilcfd program (CLI11).
//
// - A number is accepted only when it is finite and inside its documented
//   range: `->check(pilcfd::cli::finite_range(lo, hi))`. (CLI::Range alone
//   lets NaN through: every comparison with NaN is false.)
// - Any refusal of the command line exits with status 2, the documented
//   "bad input" status of every tool, after one message naming the option;
//   --help and --version exit 0. (CLI11's own codes, 105-114, are not used.)
//
// Header-only: CLI11 is a header library and common/ links nothing for it.

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

namespace pilcfd::cli {

// The exit status of a refused command line (and of every other bad input).
inline constexpr int k_bad_input = 2;

// A validator: the value parses as a finite number in [lo, hi].
inline CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream desc;
  desc << "FINITE in [" << lo << " - " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0.0;
        try {
          std::size_t used = 0;
          v = std::stod(s, &used);
          if (used != s.size()) return "'" + s + "' is not a number";
        } catch (const std::exception&) {
          return "'" + s + "' is not a number";
        }
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        if (v < lo || v > hi) {
          std::ostringstream os;
          os << s << " is outside [" << lo << ", " << hi << "]";
          return os.str();
        }
        return std::string();
      },
      desc.str());
}

// Parses the command line; on a refusal prints CLI11's message and returns
// k_bad_input (help and version: 0) in `exit_code` and false. True: go on.
inline bool parse(CLI::App& app, int argc, const char* const* argv, int& exit_code) {
  try {
    app.parse(argc, argv);
    return true;
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help or the error
    exit_code = rc == 0 ? 0 : k_bad_input;
    return false;
  }
}

}  // namespace pilcfd::cli
