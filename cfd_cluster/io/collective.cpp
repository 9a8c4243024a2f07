#include "io/collective.hpp"

#include <string>
#include <vector>

namespace pilcfd::cfd {

void collectively(BlockComm& comm, const std::function<void()>& write) {
  bool failed = false;
  std::string message;
  try {
    write();
  } catch (const std::exception& e) {
    failed = true;
    message = e.what();
  }
  // The lowest failing rank (none: comm.size()), then its message's length
  // and characters (one double each: the reductions BlockComm has).
  const int size = comm.size(), rank = comm.rank();
  const int first = static_cast<int>(-comm.max(failed ? -static_cast<double>(rank) : -static_cast<double>(size)));
  if (first >= size) return;
  const auto length = static_cast<int>(comm.max(rank == first ? static_cast<double>(message.size()) : 0.0));
  std::vector<double> mine;
  if (rank == first)
    for (const char ch : message) mine.push_back(static_cast<unsigned char>(ch));
  std::vector<int> counts(static_cast<std::size_t>(size), 0);
  counts[static_cast<std::size_t>(first)] = length;
  std::vector<double> all;
  comm.allgather(mine, counts, all);
  std::string text;
  for (const double c : all) text.push_back(static_cast<char>(static_cast<unsigned char>(c)));
  throw OutputError(text);
}

}  // namespace pilcfd::cfd
