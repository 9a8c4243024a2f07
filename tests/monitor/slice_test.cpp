// CFD slice files read back and rendered: the geometry of the picture follows
// the cell faces, the colours follow the speed, solid cells are grey, and a
// malformed file gives one error naming the file and line.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "pilcfd/monitor/slice_image.hpp"

using namespace pilcfd::monitor;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("pilcfd_slice_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The solver's format (cfd_cluster/io/slices.cpp): x stretched (faces, as the
// midpoints of the centres, at 0, 1, 2.25, 4, 6 m: cells 1, 1.25,
// 1.75, 2 m wide), y uniform (2 m); speed rows bottom (y = 1) to top (y = 3).
const char* k_slice =
    "# pilcfd-slice v1 normal=z at_m=2.5 layer=3 time_s=1.24 step=62\n"
    "# blocks: speed_mps u_mps v_mps w_mps, each n2 rows of n1 values; NaN = solid\n"
    "x y 4 2\n"
    "0.5 1.5 3 5\n"
    "1 3\n"
    "0 1 2 3\n"
    "nan 4 4 -nan\n"
    "0 1 2 3\n"
    "nan 4 4 -nan\n"
    "0 0 0 0\n"
    "nan 0 0 -nan\n"
    "0 0 0 0\n"
    "nan 0 0 -nan\n";

void write(const std::filesystem::path& f, const std::string& text) { std::ofstream(f) << text; }

std::vector<std::uint8_t> decode(const SliceImage& img, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, img.png.data(), img.png.size()));
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr));
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  return rgb;
}

}  // namespace

TEST(MonitorSlice, ReadsTheSolverFormat) {
  auto dir = temp_dir("read");
  write(dir / "slice0_step62.txt", k_slice);
  Slice s = read_slice(dir / "slice0_step62.txt");
  EXPECT_EQ(s.normal, 'z');
  EXPECT_DOUBLE_EQ(s.at_m, 2.5);
  EXPECT_DOUBLE_EQ(s.time_s, 1.24);
  EXPECT_EQ(s.step, 62);
  EXPECT_EQ(s.n1, 4);
  EXPECT_EQ(s.n2, 2);
  ASSERT_EQ(s.speed_mps.size(), 8u);
  EXPECT_DOUBLE_EQ(s.speed_mps[3], 3.0);
  EXPECT_TRUE(std::isnan(s.speed_mps[4]));
  EXPECT_TRUE(std::isnan(s.speed_mps[7]));
  std::filesystem::remove_all(dir);
}

TEST(MonitorSlice, PictureFollowsFacesColoursAndSolids) {
  auto dir = temp_dir("render");
  write(dir / "slice0_step62.txt", k_slice);
  SliceImage img = render_slice(read_slice(dir / "slice0_step62.txt"), 600);
  int w = 0, h = 0;
  auto rgb = decode(img, w, h);
  // 6 m x 4 m at 100 px/m, then a 4 px gap and a 14 px colour bar.
  ASSERT_EQ(w, 600);
  ASSERT_EQ(h, 400 + 4 + 14);
  EXPECT_DOUBLE_EQ(img.speed_max_mps, 4.0);
  EXPECT_DOUBLE_EQ(img.speed_min_mps, 0.0);
  auto px = [&](int x, int y) {
    auto i = static_cast<std::size_t>(3 * (y * w + x));
    return std::array<std::uint8_t, 3>{rgb[i], rgb[i + 1], rgb[i + 2]};
  };
  const std::array<std::uint8_t, 3> grey{128, 128, 128};
  // Bottom row (y = 1 m, image rows 200..399): speeds 0, 1, 2, 3 of 4.
  EXPECT_EQ(px(50, 300), viridis(0.0));
  EXPECT_EQ(px(150, 300), viridis(0.25));   // x = 1.5 m: the 1.25 m cell starts at x = 1 m
  EXPECT_EQ(px(224, 300), viridis(0.25));   // x = 2.245 m: still the second cell (face at 2.25 m)
  EXPECT_EQ(px(226, 300), viridis(0.5));    // x = 2.265 m: the third cell
  EXPECT_EQ(px(399, 300), viridis(0.5));    // face at 4 m
  EXPECT_EQ(px(401, 300), viridis(0.75));
  // Top row (y = 3 m): solid, 4, 4, solid.
  EXPECT_EQ(px(50, 100), grey);
  EXPECT_EQ(px(300, 100), viridis(1.0));
  EXPECT_EQ(px(599, 100), grey);
  EXPECT_EQ(px(300, 199), viridis(1.0));  // the face between the rows at image row 200
  EXPECT_EQ(px(300, 201), viridis(0.5));
  // The colour bar runs 0 .. max from left to right.
  EXPECT_EQ(px(0, 410), viridis(0.5 / 600));
  EXPECT_EQ(px(599, 410), viridis(599.5 / 600));
  std::filesystem::remove_all(dir);
}

TEST(MonitorSlice, NewestStepOfEachPlaneAndNoHalfWrittenFiles) {
  auto dir = temp_dir("newest");
  for (const char* f : {"slice0_step10.txt", "slice0_step200.txt", "slice0_step30.txt", "slice1_step5.txt",
                        "slice0_step300.txt.tmp", "notes.txt"}) {
    write(dir / f, k_slice);
  }
  auto newest = newest_slices(dir);
  ASSERT_EQ(newest.size(), 2u);
  EXPECT_EQ(newest[0].plane, 0);
  EXPECT_EQ(newest[0].step, 200);
  EXPECT_EQ(newest[1].plane, 1);
  EXPECT_EQ(newest[1].step, 5);
  EXPECT_TRUE(newest_slices(dir / "missing").empty());
  std::filesystem::remove_all(dir);
}

TEST(MonitorSlice, MalformedFilesNameTheFileAndLine) {
  auto dir = temp_dir("bad");
  std::string bad_row = k_slice;
  bad_row.replace(bad_row.find("nan 4 4 -nan"), 12, "nan 4 4");
  write(dir / "slice0_step1.txt", bad_row);
  try {
    read_slice(dir / "slice0_step1.txt");
    FAIL() << "a short row must be refused";
  } catch (const SliceError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("slice0_step1.txt:7: expected 4 values, found 3"), std::string::npos) << what;
  }
  write(dir / "slice0_step2.txt", "# something else\n");
  EXPECT_THROW(read_slice(dir / "slice0_step2.txt"), SliceError);
  std::string huge = k_slice;
  huge.replace(huge.find("x y 4 2"), 7, "x y 100000 100000");
  write(dir / "slice0_step3.txt", huge);
  EXPECT_THROW(read_slice(dir / "slice0_step3.txt"), SliceError);
  std::string short_file = k_slice;
  short_file.resize(short_file.find("0 1 2 3"));
  write(dir / "slice0_step4.txt", short_file);
  EXPECT_THROW(read_slice(dir / "slice0_step4.txt"), SliceError);
  EXPECT_THROW(read_slice(dir / "none.txt"), SliceError);
  std::filesystem::remove_all(dir);
}
