// The dashboard in a real browser: headless Chromium (Debian's chromium)
// loads the monitor's page while pilcfd-monitor-load publishes, and
//   - the DOM it dumps after a virtual-time budget holds the live values the
//     load's script implies (the page's HTML has none: only a fetch puts them there),
//   - the monitor counted the browser's /api requests,
//   - the screenshot (saved as dashboard.png beside this test's binary) shows
//     the plots' line colour and the CFD slice's colour map.
// Without chromium the test fails and says how to install it.
#include <gtest/gtest.h>
#include <png.h>
#include <signal.h>

#include <cmath>
#include <set>

#include "child_process.hpp"
#include "monitor_test_support.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

std::string chromium_path() {
  const char* env = std::getenv("PILCFD_CHROMIUM");
  return env != nullptr ? env : "/usr/bin/chromium";
}

// Runs headless Chromium on `url` with `mode` (--dump-dom or --screenshot=FILE); returns its exit status.
int run_chromium(const std::string& url, const std::string& mode, const std::filesystem::path& out,
                 const std::filesystem::path& profile) {
  std::string cmd = "timeout 120 " + chromium_path() +
                    " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                    " --disable-background-networking --disable-component-update --disable-sync"
                    " --user-data-dir=" + profile.string() + " --window-size=1400,1900 --virtual-time-budget=6000 " +
                    mode + " " + url + " > " + out.string() + " 2>> " + (profile.parent_path() / "chromium.log").string();
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A slice in the solver's format: a downwash column under a disk and a solid block on the ground.
void write_slice(const std::filesystem::path& file) {
  std::ofstream o(file);
  const int n1 = 60, n2 = 40;
  o << "# pilcfd-slice v1 normal=y at_m=0 layer=30 time_s=2.4 step=120\n"
       "# blocks: speed_mps u_mps v_mps w_mps, each n2 rows of n1 values; NaN = solid\nx z " << n1 << " " << n2 << "\n";
  for (int i = 0; i < n1; ++i) o << -30 + i + 0.5 << (i + 1 < n1 ? " " : "\n");
  for (int j = 0; j < n2; ++j) o << j + 0.5 << (j + 1 < n2 ? " " : "\n");
  for (int block = 0; block < 4; ++block) {
    for (int j = 0; j < n2; ++j) {
      for (int i = 0; i < n1; ++i) {
        double x = -30 + i + 0.5, z = j + 0.5;
        bool solid = std::abs(x - 12) < 3 && z < 5;
        double speed = 11.0 * std::exp(-x * x / 40.0) * (z < 25 ? 1.0 : std::exp(-(z - 25) * (z - 25) / 10.0));
        if (solid) o << "nan"; else o << (block == 0 ? speed : 0.0);
        o << (i + 1 < n1 ? " " : "\n");
      }
    }
  }
}

std::size_t count_pixels(const std::filesystem::path& png, std::array<int, 3> rgb, int tol, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, png.c_str())) return 0;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) return 0;
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < px.size(); i += 3) {
    bool match = true;
    for (int c = 0; c < 3; ++c) match = match && std::abs(px[i + static_cast<std::size_t>(c)] - rgb[static_cast<std::size_t>(c)]) <= tol;
    n += match ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST(MonitorDashboard, RendersLiveDataInHeadlessChromium) {
  ASSERT_TRUE(std::filesystem::exists(chromium_path()))
      << chromium_path() << " not found: the dashboard test needs Debian's chromium "
      << "(run deploy/install-deps.sh as root, or set PILCFD_CHROMIUM)";
  test::use_private_domain();
  auto dir = test::fresh_dir("monitor_dashboard");
  std::filesystem::create_directories(dir / "slices");
  write_slice(dir / "slices" / "slice0_step120.txt");
  const auto port = test::free_port();
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";
  test::PeerProcess monitor(PILCFD_MONITOR_EXE, {"--http", "127.0.0.1:" + std::to_string(port), "--quiet",
                                                 "--cfd-slices", (dir / "slices").string()});
  ASSERT_TRUE(test::wait_for_http(port, "/api/summary", 10s, [](const std::string&) { return true; }));
  test::PeerProcess load(PILCFD_MONITOR_LOAD_EXE, {"--duration-s", "60", "--sources-points", "64", "--inflow-cfd"});
  ASSERT_TRUE(test::wait_for_http(port, "/api/summary", 20s, [](const std::string& body) {
    auto j = nlohmann::json::parse(body);
    return j["topics"]["AircraftState"]["received"].get<int>() >= 200 && j["pilot_latency_ms"]["count"].get<int>() >= 50;
  })) << "no live data reached the monitor";

  ASSERT_EQ(run_chromium(url, "--dump-dom", dir / "dom.html", dir / "profile-dom"), 0)
      << "chromium failed; see " << (dir / "chromium.log");
  const std::filesystem::path shot = std::filesystem::path(PILCFD_TEST_OUTPUT_DIR) / "dashboard.png";
  std::filesystem::remove(shot);
  ASSERT_EQ(run_chromium(url, "--screenshot=" + shot.string(), dir / "screenshot.log", dir / "profile-shot"), 0);
  std::filesystem::copy_file(dir / "dom.html", std::filesystem::path(PILCFD_TEST_OUTPUT_DIR) / "dashboard_dom.html",
                             std::filesystem::copy_options::overwrite_existing);

  std::ifstream in(dir / "dom.html");
  const std::string dom((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto has = [&](const std::string& s) { return dom.find(s) != std::string::npos; };
  // The script's figures (docs in pilcfd-monitor-load): 13 ms typical pilot
  // latency, 19 ms after a late state, round trips 12..16 ms, sim RTF 0.97.
  EXPECT_TRUE(has("id=\"v-phase\">free_flight<")) << dom.substr(0, 3000);
  EXPECT_TRUE(has("id=\"v-inflow\">cfd<"));
  EXPECT_TRUE(has("id=\"v-pilot-p50\">13.00<"));
  EXPECT_TRUE(has("id=\"v-pilot-max\">19.00<"));
  EXPECT_TRUE(has("id=\"v-rt-max\">16.00<"));
  EXPECT_TRUE(has("id=\"v-staleness\">20.0<"));
  EXPECT_TRUE(has("id=\"v-yaw\">90.00<"));
  EXPECT_TRUE(has("<tr id=\"process-pilcfd-sim\"><td>pilcfd-sim</td><td>0.97</td>"));
  EXPECT_TRUE(has("<tr id=\"topic-AircraftState\"><td>AircraftState</td>"));
  EXPECT_TRUE(has("plane 0 (y = 0.00 m), step 120"));
  EXPECT_TRUE(has("/api/slice.png?q=0&amp;step=120"));
  EXPECT_TRUE(has("class=\"link good\"") || has("id=\"link\" class=\"good\">live "));
  std::size_t plots = 0;
  for (auto at = dom.find("class=\"uplot"); at != std::string::npos; at = dom.find("class=\"uplot", at + 1)) ++plots;
  EXPECT_EQ(plots, 7u) << "every chart is drawn by uPlot";

  // The monitor saw the browser fetch the live data (two page loads).
  auto clients = nlohmann::json::parse(test::http_get(port, "/api/clients")->body);
  const nlohmann::json* browser = nullptr;
  for (const auto& c : clients) {
    if (c["user_agent"].get<std::string>().find("HeadlessChrome") != std::string::npos) browser = &c;
  }
  ASSERT_NE(browser, nullptr) << clients.dump();
  const auto& req = (*browser)["requests"];
  EXPECT_EQ(req["/"], 2);
  EXPECT_GE(req["/api/summary"].get<int>(), 4) << req.dump();
  EXPECT_GE(req["/api/series"].get<int>(), 4) << req.dump();
  EXPECT_GE(req["/api/slice.png"].get<int>(), 2) << req.dump();

  // The screenshot: chart lines (#0b6bcb, the first series colour) and the
  // slice's colour map (viridis' top, the jet core) are on it.
  int w = 0, h = 0;
  EXPECT_GT(count_pixels(shot, {11, 107, 203}, 12, w, h), 1500u) << shot;
  EXPECT_EQ(w, 1400);
  EXPECT_EQ(h, 1900);
  EXPECT_GT(count_pixels(shot, {253, 231, 37}, 40, w, h), 200u) << shot;

  load.send_signal(SIGTERM);
  monitor.send_signal(SIGTERM);
  EXPECT_EQ(load.wait_exit(15s), 0);
  EXPECT_EQ(monitor.wait_exit(15s), 0);
  std::filesystem::remove_all(dir);
}
