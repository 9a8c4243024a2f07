// pilcfd-linkem: a userspace link emulator for the namespace lab, where the
// kernel has no sch_netem (deploy/lab/netns.sh, docs/deploy.md "Faults").
// It carries one host's link: two TAP devices, A (the host's lab0, in its
// namespace) and B (the switch port, on br0 in the switch namespace), made
// beforehand (`ip tuntap add ... mode tap`), and forwards each Ethernet
// frame from one to the other through a LinkDirection (impairment.hpp):
// dropped (loss, cut) or queued until its delivery time.
//
//   pilcfd-linkem --netns-a NS --dev-a DEV --netns-b NS --dev-b DEV --control FILE
//                 [--applied FILE] [--stats FILE] [--seed N]
//   pilcfd-linkem --check WORDS...   checks settings words, exit 0 or 2 with the reason
//
// The control file holds the settings words (impairment.hpp); they are read
// at start and on SIGHUP, both directions alike; what was applied (or the
// error, the old settings kept) goes to --applied, written into place, so a
// caller can wait for it. SIGUSR1 writes --stats (frames in, dropped by
// loss / cut / a full queue, delivered, per direction); SIGTERM / SIGINT
// write it and end. Every wait is ppoll on the two devices and a signalfd,
// with the time to the next delivery as its timeout: nothing spins.
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "impairment.hpp"
#include "pilcfd/common/files.hpp"

namespace {

using pilcfd::lab::LinkDirection;
using pilcfd::lab::LinkSettings;

constexpr std::size_t k_max_frame = 65536;
constexpr std::size_t k_queue_limit = 10000;  // frames per direction (netem's default limit is 1000)

double now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "pilcfd-linkem: " << what << "\n";
  std::exit(2);
}

// Opens TAP `dev` in namespace `ns` (a name under /run/netns): the device
// belongs to the namespace it was made in, so this process enters it to
// attach; the file descriptor works from any namespace afterwards.
int open_tap(const std::string& ns, const std::string& dev) {
  const std::string ns_path = "/run/netns/" + ns;
  const int nsfd = open(ns_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (nsfd < 0) fail("cannot open " + ns_path + ": " + std::strerror(errno));
  if (setns(nsfd, CLONE_NEWNET) != 0) fail("setns " + ns_path + ": " + std::strerror(errno));
  close(nsfd);
  const int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(std::string("cannot open /dev/net/tun: ") + std::strerror(errno));
  ifreq ifr{};
  ifr.ifr_flags = IFF_TAP | IFF_NO_PI;
  if (dev.size() >= IFNAMSIZ) fail("--dev: '" + dev + "' is longer than " + std::to_string(IFNAMSIZ - 1) + " characters");
  std::strncpy(ifr.ifr_name, dev.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, TUNSETIFF, &ifr) != 0) fail("TUNSETIFF " + dev + " in " + ns + ": " + std::strerror(errno));
  return fd;
}

std::vector<std::string> words_of(const std::string& text) {
  std::istringstream is(text);
  std::vector<std::string> w;
  for (std::string x; is >> x;) w.push_back(x);
  return w;
}

// Into place (a temporary, synced, renamed), so a reader never sees half;
// a failed write is reported and the emulator goes on.
void write_into_place(const std::string& file, const std::string& text) {
  if (file.empty()) return;
  try {
    pilcfd::files::write_text_atomically(file, text);
  } catch (const std::exception& e) {
    std::cerr << "pilcfd-linkem: " << e.what() << "\n";
  }
}

struct Queued {
  double at_s;
  std::vector<unsigned char> frame;
};

struct Direction {
  std::string name;
  int from = -1, to = -1;
  LinkDirection link;
  std::deque<Queued> queue;  // in delivery order (LinkDirection keeps frames in order)
  std::uint64_t in = 0, lost = 0, cut = 0, overflow = 0, delivered = 0, write_errors = 0;
  explicit Direction(std::uint64_t seed) : link(seed) {}
};

std::string stats_json(const std::array<Direction, 2>& d, const LinkSettings& s) {
  std::ostringstream o;
  o << "{\"settings\": \"" << pilcfd::lab::describe(s) << "\"";
  for (const Direction& x : d) {
    o << ", \"" << x.name << "\": {\"frames_in\": " << x.in << ", \"dropped_loss\": " << x.lost
      << ", \"dropped_cut\": " << x.cut << ", \"dropped_queue_full\": " << x.overflow << ", \"delivered\": " << x.delivered
      << ", \"write_errors\": " << x.write_errors << ", \"queued\": " << x.queue.size() << "}";
  }
  o << "}\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--check") {
    try {
      const LinkSettings s = pilcfd::lab::parse_settings({args.begin() + 1, args.end()});
      std::cout << pilcfd::lab::describe(s) << "\n";
      return 0;
    } catch (const std::invalid_argument& e) {
      std::cerr << "pilcfd-linkem: " << e.what() << "\n";
      return 2;
    }
  }
  std::string ns_a, dev_a, ns_b, dev_b, control, applied, stats;
  std::uint64_t seed = 1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) fail(args[i] + ": needs a value");
      return args[++i];
    };
    const std::string& k = args[i];
    if (k == "--netns-a") ns_a = value();
    else if (k == "--dev-a") dev_a = value();
    else if (k == "--netns-b") ns_b = value();
    else if (k == "--dev-b") dev_b = value();
    else if (k == "--control") control = value();
    else if (k == "--applied") applied = value();
    else if (k == "--stats") stats = value();
    else if (k == "--seed") {
      const std::string v = value();
      try {
        seed = std::stoull(v);
      } catch (const std::exception&) {
        fail("--seed: '" + v + "' is not a whole number of 0 or more");
      }
    } else {
      fail("unknown option '" + k + "' (--netns-a --dev-a --netns-b --dev-b --control [--applied --stats --seed], or --check WORDS)");
    }
  }
  if (ns_a.empty() || dev_a.empty() || ns_b.empty() || dev_b.empty() || control.empty()) {
    fail("--netns-a, --dev-a, --netns-b, --dev-b and --control are required");
  }
  // The signals arrive on a descriptor (no handler runs between frames).
  sigset_t mask;
  sigemptyset(&mask);
  for (int s : {SIGHUP, SIGUSR1, SIGTERM, SIGINT}) sigaddset(&mask, s);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  const int sigfd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
  if (sigfd < 0) fail(std::string("signalfd: ") + std::strerror(errno));

  std::array<Direction, 2> dir{Direction(seed), Direction(seed * 2654435761ULL + 1)};
  dir[0].name = "a_to_b";
  dir[1].name = "b_to_a";
  const int fd_a = open_tap(ns_a, dev_a);
  const int fd_b = open_tap(ns_b, dev_b);
  dir[0].from = fd_a, dir[0].to = fd_b;
  dir[1].from = fd_b, dir[1].to = fd_a;

  LinkSettings current;
  auto reload = [&] {
    std::ifstream in(control);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      write_into_place(applied, "error: cannot read " + control + "\n");
      return;
    }
    try {
      current = pilcfd::lab::parse_settings(words_of(text.str()));
      for (Direction& d : dir) d.link.set(current);
      write_into_place(applied, pilcfd::lab::describe(current) + "\n");
    } catch (const std::invalid_argument& e) {
      write_into_place(applied, std::string("error: ") + e.what() + "\n");
      std::cerr << "pilcfd-linkem: " << control << ": " << e.what() << " (settings kept: "
                << pilcfd::lab::describe(current) << ")\n";
    }
  };
  reload();

  std::vector<unsigned char> buf(k_max_frame);
  for (;;) {
    // Wait for a frame, a signal or the next delivery, whichever is first.
    double next = -1.0;
    for (const Direction& d : dir) {
      if (!d.queue.empty() && (next < 0.0 || d.queue.front().at_s < next)) next = d.queue.front().at_s;
    }
    timespec timeout{};
    timespec* tp = nullptr;
    if (next >= 0.0) {
      const double wait = std::max(0.0, next - now_s());
      timeout.tv_sec = static_cast<time_t>(wait);
      timeout.tv_nsec = static_cast<long>((wait - std::floor(wait)) * 1e9);
      tp = &timeout;
    }
    pollfd fds[3] = {{fd_a, POLLIN, 0}, {fd_b, POLLIN, 0}, {sigfd, POLLIN, 0}};
    if (ppoll(fds, 3, tp, nullptr) < 0 && errno != EINTR) fail(std::string("ppoll: ") + std::strerror(errno));
    if (fds[2].revents & POLLIN) {
      signalfd_siginfo si{};
      while (read(sigfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
        if (si.ssi_signo == SIGHUP) reload();
        else if (si.ssi_signo == SIGUSR1) write_into_place(stats, stats_json(dir, current));
        else {
          write_into_place(stats, stats_json(dir, current));
          return 0;
        }
      }
    }
    for (int i = 0; i < 2; ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      Direction& d = dir[static_cast<std::size_t>(i)];
      for (;;) {
        const ssize_t n = read(d.from, buf.data(), buf.size());
        if (n <= 0) break;
        ++d.in;
        const double t = now_s();
        const auto at = d.link.admit(t);
        if (!at) {
          ++(d.link.settings().cut ? d.cut : d.lost);
          continue;
        }
        if (d.queue.size() >= k_queue_limit) {
          ++d.overflow;
          continue;
        }
        d.queue.push_back(Queued{*at, std::vector<unsigned char>(buf.begin(), buf.begin() + n)});
      }
    }
    const double t = now_s();
    for (Direction& d : dir) {
      while (!d.queue.empty() && d.queue.front().at_s <= t) {
        const std::vector<unsigned char>& f = d.queue.front().frame;
        if (write(d.to, f.data(), f.size()) == static_cast<ssize_t>(f.size())) ++d.delivered;
        else ++d.write_errors;
        d.queue.pop_front();
      }
    }
  }
}
