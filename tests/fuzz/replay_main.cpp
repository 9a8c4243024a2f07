// Bounded, deterministic driver for a libFuzzer target built without
// libFuzzer (g++ in CI; cmake/PilcfdFuzz.cmake): LLVMFuzzerTestOneInput is
// fed every seed file, then --mutations inputs derived from the seeds by a
// fixed-seed generator (byte flips, interesting values, insertions,
// deletions, splices, numbers in text swapped for extreme ones), so each run
// tests exactly the same inputs and a failure is reproducible by its index.
//
//     NAME_replay [--mutations N] [--first K] SEED_DIR_OR_FILE...
//
// Prints the number of inputs run; a crash, sanitizer report or abort inside
// the target is the failure (the process dies with its report).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes read_file(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Values that break parsers more often than random ones.
constexpr std::uint8_t k_bytes[] = {0x00, 0x01, 0x7f, 0x80, 0xff, 0xfe, '\n', '"', '[', ']', '=', '.', '-', '#'};
constexpr std::string_view k_numbers[] = {"0", "-0", "-1", "nan", "inf", "-inf", "1e308", "-1e309",
                                          "4294967296", "18446744073709551616", "9223372036854775807",
                                          "-9223372036854775808", "1e-320", "0.5", "3"};

void mutate_once(Bytes& b, const std::vector<Bytes>& seeds, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 8) {
    case 0:  // flip a bit
      if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      break;
    case 1:  // an interesting byte
      if (!b.empty()) b[pick(b.size())] = k_bytes[pick(std::size(k_bytes))];
      break;
    case 2: {  // an interesting 32- or 64-bit word (either byte order)
      const std::uint64_t words[] = {0, ~0ull, 0x7fffffffull, 0x80000000ull, 0xffffffffull, 0x7ff8000000000000ull,
                                     0x7ff0000000000000ull, 0x000000007fc00000ull, 1ull << 62, 6, 7};
      std::uint64_t w = words[pick(std::size(words))];
      const std::size_t n = rng() % 2 ? 8 : 4;
      if (b.size() >= n) {
        const std::size_t at = pick(b.size() - n + 1);
        if (rng() % 2) w = __builtin_bswap64(w) >> (n == 4 ? 32 : 0);
        std::memcpy(b.data() + at, &w, n);
      }
      break;
    }
    case 3: {  // insert bytes
      const std::size_t at = pick(b.size() + 1);
      const std::size_t n = 1 + pick(16);
      Bytes ins(n);
      for (auto& c : ins) c = static_cast<std::uint8_t>(rng());
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), ins.begin(), ins.end());
      break;
    }
    case 4: {  // erase a range, or truncate
      if (b.empty()) break;
      const std::size_t at = pick(b.size());
      const std::size_t n = rng() % 4 == 0 ? b.size() - at : 1 + pick(std::min<std::size_t>(32, b.size() - at));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
    case 5: {  // duplicate a range
      if (b.empty()) break;
      const std::size_t at = pick(b.size());
      const std::size_t n = 1 + pick(std::min<std::size_t>(64, b.size() - at));
      const Bytes chunk(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), chunk.begin(), chunk.end());
      break;
    }
    case 6: {  // splice another seed's bytes in
      const Bytes& o = seeds[pick(seeds.size())];
      if (o.empty()) break;
      const std::size_t from = pick(o.size());
      const std::size_t n = 1 + pick(std::min<std::size_t>(64, o.size() - from));
      const std::size_t at = pick(b.size() + 1);
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), o.begin() + static_cast<std::ptrdiff_t>(from),
               o.begin() + static_cast<std::ptrdiff_t>(from + n));
      break;
    }
    default: {  // replace a number in text by an extreme one
      std::vector<std::size_t> starts;
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b[i] >= '0' && b[i] <= '9' && (i == 0 || !(b[i - 1] >= '0' && b[i - 1] <= '9'))) starts.push_back(i);
      if (starts.empty()) break;
      const std::size_t at = starts[pick(starts.size())];
      std::size_t end = at;
      while (end < b.size() && ((b[end] >= '0' && b[end] <= '9') || b[end] == '.' || b[end] == 'e')) ++end;
      const std::string_view r = k_numbers[pick(std::size(k_numbers))];
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(end));
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), r.begin(), r.end());
      break;
    }
  }
}

void run(const Bytes& b) { LLVMFuzzerTestOneInput(b.data(), b.size()); }

}  // namespace

int main(int argc, char** argv) {
  long mutations = 1000, first = 0;
  std::vector<std::filesystem::path> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--mutations" || a == "--first") && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < 0) {
        std::fprintf(stderr, "%s: %s needs a whole number >= 0, not '%s'\n", argv[0], a.c_str(), argv[i]);
        return 2;
      }
      (a == "--mutations" ? mutations : first) = v;
    } else {
      paths.emplace_back(a);
    }
  }
  std::vector<std::filesystem::path> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "%s: no seed file or folder %s\n", argv[0], p.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());  // directory order is not deterministic
  if (files.empty()) {
    std::fprintf(stderr, "%s: no seeds given (usage: %s [--mutations N] [--first K] SEEDS...)\n", argv[0], argv[0]);
    return 2;
  }
  std::vector<Bytes> seeds;
  for (const auto& f : files) seeds.push_back(read_file(f));
  for (const Bytes& s : seeds) run(s);
  run({});
  for (long k = first; k < first + mutations; ++k) {
    // Input k depends on k alone: rerun one with --first k --mutations 1.
    std::mt19937_64 rng(0x9e3779b97f4a7c15ull ^ static_cast<std::uint64_t>(k));
    Bytes b = seeds[static_cast<std::size_t>(k) % seeds.size()];
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int m = 0; m < n; ++m) mutate_once(b, seeds, rng);
    run(b);
  }
  std::printf("%s: %zu seeds and %ld mutations run\n", argv[0], seeds.size() + 1, mutations);
  return 0;
}
