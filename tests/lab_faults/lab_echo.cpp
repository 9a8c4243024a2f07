// pilcfd-lab-echo: a ping over UDP for the link emulator's test (ICMP ping
// is not installed here, and a UDP echo measures what DDS would meet).
//   pilcfd-lab-echo serve PORT                     answer every datagram with itself
//   pilcfd-lab-echo probe ADDR PORT COUNT TIMEOUT_MS [INTERVAL_MS]
//       COUNT probes one at a time, each waited for up to TIMEOUT_MS (a
//       reply to an earlier probe is passed over), INTERVAL_MS apart; prints
//       one JSON line: sent, received, and the round trips in ms (each, mean,
//       standard deviation).
// Every wait is a blocking receive with a timeout (poll): no spinning.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

double now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

int usage() {
  std::cerr << "usage: pilcfd-lab-echo serve PORT | probe ADDR PORT COUNT TIMEOUT_MS [INTERVAL_MS]\n";
  return 2;
}

int serve(int port) {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::perror("pilcfd-lab-echo: bind");
    return 1;
  }
  char buf[2048];
  for (;;) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(s, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n > 0) sendto(s, buf, static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from), len);
  }
}

int probe(const std::string& addr, int port, int count, double timeout_ms, double interval_ms) {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, addr.c_str(), &to.sin_addr) != 1) return usage();
  std::vector<double> rtt;
  for (std::uint64_t seq = 1; seq <= static_cast<std::uint64_t>(count); ++seq) {
    const double t0 = now_ms();
    sendto(s, &seq, sizeof seq, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
    for (;;) {
      const double left = timeout_ms - (now_ms() - t0);
      if (left <= 0.0) break;
      pollfd p{s, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(std::ceil(left))) <= 0) continue;
      std::uint64_t got = 0;
      if (recv(s, &got, sizeof got, 0) == static_cast<ssize_t>(sizeof got) && got == seq) {
        rtt.push_back(now_ms() - t0);
        break;
      }
    }
    if (interval_ms > 0.0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(interval_ms));
  }
  double mean = 0.0, var = 0.0;
  for (double r : rtt) mean += r;
  if (!rtt.empty()) mean /= static_cast<double>(rtt.size());
  for (double r : rtt) var += (r - mean) * (r - mean);
  const double sd = rtt.size() > 1 ? std::sqrt(var / static_cast<double>(rtt.size() - 1)) : 0.0;
  std::cout << "{\"sent\": " << count << ", \"received\": " << rtt.size() << ", \"rtt_mean_ms\": " << mean
            << ", \"rtt_std_ms\": " << sd << ", \"rtt_ms\": [";
  for (std::size_t i = 0; i < rtt.size(); ++i) std::cout << (i ? ", " : "") << rtt[i];
  std::cout << "]}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 2 && a[0] == "serve") return serve(std::stoi(a[1]));
    if ((a.size() == 5 || a.size() == 6) && a[0] == "probe") {
      return probe(a[1], std::stoi(a[2]), std::stoi(a[3]), std::stod(a[4]), a.size() == 6 ? std::stod(a[5]) : 0.0);
    }
  } catch (const std::exception&) {
  }
  return usage();
}
