#include "io/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "io/collective.hpp"
#include "pilcfd/common/files.hpp"

namespace pilcfd::cfd {
namespace {

struct Header {
  char magic[8];
  unsigned version;
  int rank, ranks;
  int global_n[3], offset[3], local_n[3];
  long long step;
  double time_s;
  unsigned long long values;  // values per array
  unsigned velocity_bytes;    // 4: float velocity, 8: double (the pressure is double)
};

std::string rank_file(int rank, long long step) {
  return "rank" + std::to_string(rank) + ".step" + std::to_string(step) + ".bin";
}

// Collective: rank 0 writes the manifest naming step h.step's set into
// place, then removes the set the manifest named before.
void write_manifest(BlockComm& comm, const std::filesystem::path& dir, const Header& h) {
  collectively(comm, [&] {
    if (h.rank != 0) return;
    // Previous set, to delete once the new manifest is in place.
    long long old_step = -1;
    {
      std::ifstream m(dir / "manifest");
      std::string key;
      while (m >> key) {
        if (key == "step") m >> old_step;
        else { std::string v; m >> v; }
      }
    }
    files::write_atomically(dir / "manifest", [&](std::ostream& m) {
      m << "format pilcfd-cfd-checkpoint\nversion " << kCheckpointVersion << "\nranks " << h.ranks << "\nstep "
        << h.step << "\ntime_s " << std::hexfloat << h.time_s << std::defaultfloat << "\ncells " << h.global_n[0] << "x"
        << h.global_n[1] << "x" << h.global_n[2] << "\n";
    });
    if (old_step >= 0 && old_step != h.step)
      for (int r = 0; r < h.ranks; ++r) std::filesystem::remove(dir / rank_file(r, old_step));
  });
}

}  // namespace

void write_checkpoint(const std::filesystem::path& dir, const FlowSolver& s) {
  collectively(s.comm(), [&] { std::filesystem::create_directories(dir); });
  const Block& b = s.block();
  Header h{};
  std::memcpy(h.magic, "PILCFDCK", 8);
  h.version = kCheckpointVersion;
  h.rank = s.comm().rank();
  h.ranks = s.comm().size();
  for (int d = 0; d < 3; ++d) {
    const auto& a = b.axis[static_cast<std::size_t>(d)];
    h.global_n[d] = a.global_n;
    h.offset[d] = a.offset;
    h.local_n[d] = a.n;
  }
  h.step = s.step_count();
  h.time_s = s.time_s();
  h.values = s.velocity(0).size();
  h.velocity_bytes = sizeof(FlowSolver::Real);
  // The rank file: the header, then u, v, w and p as stored.
  const files::Bytes pieces[] = {{&h, sizeof(h)},
                                 {s.velocity(0).data(), s.velocity(0).size() * sizeof(FlowSolver::Real)},
                                 {s.velocity(1).data(), s.velocity(1).size() * sizeof(FlowSolver::Real)},
                                 {s.velocity(2).data(), s.velocity(2).size() * sizeof(FlowSolver::Real)},
                                 {s.pressure().data(), s.pressure().size() * sizeof(double)}};
  // Every rank's file is in place before the manifest names the set (each
  // agreement is also the barrier); a set that fails part way is removed,
  // and the previous manifest still names the previous set.
  const auto mine = dir / rank_file(h.rank, h.step);
  const bool replaces = std::filesystem::exists(mine);  // a set of this step already there stays
  try {
    collectively(s.comm(), [&] { files::write_bytes_atomically(mine, pieces, std::size(pieces)); });
    write_manifest(s.comm(), dir, h);
  } catch (const OutputError&) {
    std::error_code ec;
    if (!replaces) std::filesystem::remove(mine, ec);
    throw;
  }
}

void read_checkpoint(const std::filesystem::path& dir, FlowSolver& s) {
  std::ifstream m(dir / "manifest");
  if (!m) throw std::runtime_error("no checkpoint manifest in " + dir.string());
  std::string key, format;
  long long step = -1;
  unsigned version = 0;
  int ranks = 0;
  while (m >> key) {
    if (key == "format") m >> format;
    else if (key == "version") m >> version;
    else if (key == "ranks") m >> ranks;
    else if (key == "step") m >> step;
    else { std::string v; m >> v; }
  }
  if (format != "pilcfd-cfd-checkpoint" || version != kCheckpointVersion)
    throw std::runtime_error("checkpoint " + dir.string() + ": format/version " + format + " " + std::to_string(version) +
                             ", this solver reads version " + std::to_string(kCheckpointVersion));
  if (ranks != s.comm().size())
    throw std::runtime_error("checkpoint " + dir.string() + " was written by " + std::to_string(ranks) +
                             " ranks; run with the same count");
  const auto path = dir / rank_file(s.comm().rank(), step);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open " + path.string());
  Header h{};
  bool ok = std::fread(&h, sizeof(h), 1, f) == 1 && std::memcmp(h.magic, "PILCFDCK", 8) == 0 && h.version == kCheckpointVersion;
  const Block& b = s.block();
  for (int d = 0; d < 3 && ok; ++d) {
    const auto& a = b.axis[static_cast<std::size_t>(d)];
    ok = h.global_n[d] == a.global_n && h.offset[d] == a.offset && h.local_n[d] == a.n;
  }
  ok = ok && h.values == s.velocity(0).size();
  if (!ok) {
    std::fclose(f);
    throw std::runtime_error("checkpoint " + path.string() + " does not match this grid / decomposition");
  }
  if (h.velocity_bytes != sizeof(FlowSolver::Real)) {
    std::fclose(f);
    throw std::runtime_error("checkpoint " + path.string() + " holds " + std::to_string(8 * h.velocity_bytes) +
                             "-bit velocities; this solver stores " + std::to_string(8 * sizeof(FlowSolver::Real)) + "-bit");
  }
  for (int c = 0; c < 3; ++c)
    ok = ok && std::fread(s.velocity(c).data(), sizeof(FlowSolver::Real), s.velocity(c).size(), f) == s.velocity(c).size();
  ok = ok && std::fread(s.pressure().raw().data(), sizeof(double), s.pressure().size(), f) == s.pressure().size();
  std::fclose(f);
  if (!ok) throw std::runtime_error("checkpoint " + path.string() + " is truncated");
  s.set_time(h.time_s, h.step);
  s.fill_velocity_ghosts();
}

}  // namespace pilcfd::cfd
