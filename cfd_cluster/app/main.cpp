// pilcfd-cfd-solver: the CFD solver. Run alone (mpiexec -n N) it is the
// standalone run with prescribed sources (airwake generation, validation,
// benchmarks); started beside pilcfd-cfd-bridge in one MPMD job (mpirun -np
// 1 pilcfd-cfd-bridge ... : -np N pilcfd-cfd-solver ...) it is the coupled
// run, its sources from the flight model (docs/cfd_bridge.md).
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "config/case_config.hpp"
#include "coupled/coupled_solver.hpp"
#include "exchange/freed_memory.hpp"
#include "mpmd/mpmd.hpp"
#include "pilcfd/common/config.hpp"
#include "run/solver_run.hpp"

namespace {

using namespace pilcfd::cfd;

void print_result(const nlohmann::json& result, bool json) {
  if (json) {
    std::cout << result.dump(2) << std::endl;
    return;
  }
  std::cout << "cells " << result["cells"] << ", ranks " << result["ranks"] << ", " << result["steps"]
            << " steps: wall " << result["wall_s_per_step_p50"] << " s/step (p50), real-time factor "
            << result["real_time_factor"] << "\n";
  if (result.contains("disk_mean_velocity_mps"))
    std::cout << "disk mean velocity " << result["disk_mean_velocity_mps"] << " m/s, v_h " << result["momentum_vh_mps"]
              << " m/s, ratio " << result["disk_velocity_over_vh"] << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  pilcfd::cfd::hold_freed_memory();
  // MPI_THREAD_FUNNELED: the coupled run's search thread makes no MPI call.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MpmdWorld world = join_mpmd(MPI_COMM_WORLD);
  int rank = 0;
  MPI_Comm_rank(world.local, &rank);
  CLI::App app{"pilcfd CFD solver (standalone, or coupled beside pilcfd-cfd-bridge)"};
  std::string case_file, out_dir, exchange_dir, search = "indexed";
  long long steps = -1;
  bool bench = false, json = false, unbounded = false, sequential = false;
  app.add_option("--case", case_file, "scenario TOML")->required();
  app.add_option("--steps", steps, "steps to run (standalone; default: cfd.numerics.steps)");
  app.add_option("--out", out_dir, "output folder (default: cfd.output.dir)");
  app.add_flag("--bench", bench, "benchmark: no file output, timing statistics");
  app.add_flag("--json", json, "print the result as JSON");
  // The coupling study's variants (docs/cfd_bridge.md, "Coupling study").
  app.add_option("--exchange-dir", exchange_dir, "coupled through files in this folder instead of the bridge (study)");
  app.add_option("--search", search, "coupled: cell search")->check(CLI::IsMember({"indexed", "kd_tree", "brute_force"}));
  app.add_flag("--unbounded", unbounded, "coupled: every rank searches every point (study)");
  app.add_flag("--sequential", sequential, "coupled: search after the step instead of on its own thread (study)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
    leave_mpmd(world);
    MPI_Finalize();
    return rc;
  }
  int rc = 0;
  try {
    if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("the MPI library gives no MPI_THREAD_FUNNELED");
    CaseConfig cfg = load_case(case_file);
    const bool coupled = world.coupled() || !exchange_dir.empty();
    if (coupled && !cfg.coupling.enabled)
      throw pilcfd::config::ConfigError(case_file + ": coupling.mode: a coupled run needs [coupling] mode = \"full\"");
    RunOptions opt;
    opt.steps = steps;
    opt.out_dir = out_dir;
    opt.write_outputs = !bench;
    if (bench && !coupled) {
      const long long n = steps >= 0 ? steps : cfg.steps;
      opt.warmup_steps = static_cast<int>(std::min<long long>(5, n / 10));
    }
    SolverRun run(std::move(cfg), world.local, opt);
    if (coupled) {
      CouplingOptions copt;
      copt.search.method = search == "kd_tree" ? SearchMethod::kd_tree : search == "brute_force" ? SearchMethod::brute_force : SearchMethod::indexed;
      copt.search.bounded = !unbounded;
      copt.overlap = !sequential;
      std::unique_ptr<ManagerLink> link;
      if (rank == 0) link = exchange_dir.empty() ? make_intercomm_link(world.inter) : make_file_link(exchange_dir);
      CoupledSolver(run, std::move(link), copt).run();
    } else {
      const auto result = run.run();
      if (rank == 0) print_result(result, json);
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
  leave_mpmd(world);
  MPI_Finalize();
  return rc;
}
