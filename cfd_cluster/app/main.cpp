// pilcfd-cfd-solver: the standalone CFD run (prescribed sources) for airwake
// generation, validation and benchmarks. Run with mpirun -n N.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "app/case_config.hpp"
#include "app/solver_run.hpp"
#include "pilcfd/common/config.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  CLI::App app{"pilcfd CFD solver (standalone, prescribed sources)"};
  std::string case_file, out_dir;
  long long steps = -1;
  bool bench = false, json = false;
  app.add_option("--case", case_file, "scenario TOML")->required();
  app.add_option("--steps", steps, "steps to run (default: cfd.numerics.steps)");
  app.add_option("--out", out_dir, "output folder (default: cfd.output.dir)");
  app.add_flag("--bench", bench, "benchmark: no file output, timing statistics");
  app.add_flag("--json", json, "print the result as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    MPI_Finalize();
    return rc;
  }
  int rc = 0;
  try {
    pilcfd::cfd::CaseConfig cfg = pilcfd::cfd::load_case(case_file);
    pilcfd::cfd::RunOptions opt;
    opt.steps = steps;
    opt.out_dir = out_dir;
    opt.write_outputs = !bench;
    if (bench) {
      const long long n = steps >= 0 ? steps : cfg.steps;
      opt.warmup_steps = static_cast<int>(std::min<long long>(5, n / 10));
    }
    pilcfd::cfd::SolverRun run(std::move(cfg), MPI_COMM_WORLD, opt);
    const auto result = run.run();
    if (rank == 0) {
      if (json) {
        std::cout << result.dump(2) << std::endl;
      } else {
        std::cout << "cells " << result["cells"] << ", ranks " << result["ranks"] << ", " << result["steps"]
                  << " steps: wall " << result["wall_s_per_step_p50"] << " s/step (p50), real-time factor "
                  << result["real_time_factor"] << "\n";
        if (result.contains("disk_mean_velocity_mps"))
          std::cout << "disk mean velocity " << result["disk_mean_velocity_mps"] << " m/s, v_h "
                    << result["momentum_vh_mps"] << " m/s, ratio " << result["disk_velocity_over_vh"] << "\n";
      }
    }
  } catch (const pilcfd::config::ConfigError& e) {
    if (rank == 0) std::fprintf(stderr, "pilcfd-cfd-solver: refused: %s\n", e.what());
    rc = 2;
  } catch (const std::exception& e) {
    // Run-time errors can be local to one rank: report and abort the job so
    // no rank waits forever in a collective.
    std::fprintf(stderr, "pilcfd-cfd-solver: rank %d: error: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return rc;
}
