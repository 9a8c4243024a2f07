// pilcfd-ground-effect: prints the classical ground-effect references of
// pilcfd/common/ground_effect.hpp (the one definition) for given rotor
// heights, as JSON, so that the validation reports (run_validation.py) read
// them instead of writing the formulas again:
//
//   pilcfd-ground-effect 0.55 0.73 1.0
//   [{"z_over_R": 0.55, "cheeseman_bennett_power_ratio": ..., "hayden_power_ratio": ...}, ...]
//
// z/R is the rotor hub's height above the ground over the rotor radius;
// the power ratios are P_IGE / P_OGE at constant thrust (hover, mu = 0).
// Each height must be finite and in [0.3, 100]; otherwise exit status 2.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "pilcfd/common/cli.hpp"
#include "pilcfd/common/ground_effect.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-ground-effect: the Cheeseman-Bennett and Hayden references as JSON"};
  std::vector<double> heights;
  // Below z/R = 0.3 the image model's ratio falls to 0 (at z = R/4); far
  // above 100 both ratios are 1.
  app.add_option("z_over_R", heights, "rotor heights above the ground over R (0.3 - 100)")
      ->required()
      ->check(pilcfd::cli::finite_range(0.3, 100.0));
  if (int rc = 0; !pilcfd::cli::parse(app, argc, argv, rc)) return rc;
  namespace ge = pilcfd::ground_effect;
  nlohmann::json out = nlohmann::json::array();
  for (const double zr : heights)
    out.push_back({{"z_over_R", zr},
                   {"cheeseman_bennett_power_ratio", ge::cheeseman_bennett_power_ratio(1.0, zr)},
                   {"hayden_power_ratio", ge::hayden_power_ratio(1.0, zr)}});
  std::cout << out.dump() << "\n";
  return 0;
}
