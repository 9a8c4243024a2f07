#pragma once
// Writing an output from a collective call. A write can fail on one rank
// only (rank 0's slice, manifest or airwake frame; one rank's own checkpoint
// or VTK piece): if that rank threw alone, the others would go on into the
// next collective and wait there forever. collectively() runs the write on
// this rank, then every rank learns whether any failed, and every rank
// throws the same OutputError carrying the message of the lowest rank that
// failed, so the ranks stop together and the solver's main reports the
// failure once (docs/cfd.md, "Outputs and exit statuses").

#include <functional>
#include <stdexcept>

#include "numerics/comm.hpp"

namespace pilcfd::cfd {

// An output file that could not be written; the message names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Collective over `comm`: runs `write` (which may do nothing on some ranks);
// throws OutputError on every rank if it threw on any.
void collectively(BlockComm& comm, const std::function<void()>& write);

}  // namespace pilcfd::cfd
