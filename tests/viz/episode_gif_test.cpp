// SPDX-License-Identifier: MIT
#include "magex/viz/episode_gif.hpp"

#include <gif_lib.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/episode_timeline.hpp"
#include "test_support.hpp"

namespace magex::viz {
namespace {

using ::testing::HasSubstr;

const char* const kHall = R"(
  ######################
  #........#...........#
  #........#...........#
  #....................#
  #........#...........#
  ####.#########.#######
  #....................#
  #....................#
  ######################
)";

// A GIF read back with giflib, its frames composed as a viewer shows them.
class DecodedGif {
 public:
  explicit DecodedGif(const std::filesystem::path& path) {
    int error = 0;
    GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
    if (gif == nullptr)
      throw std::runtime_error(GifErrorString(error));
    if (DGifSlurp(gif) != GIF_OK) {
      DGifCloseFile(gif, &error);
      throw std::runtime_error("cannot read " + path.string());
    }
    width = gif->SWidth;
    height = gif->SHeight;
    std::vector<int> screen(static_cast<std::size_t>(width * height), 0);
    for (int k = 0; k < gif->ImageCount; ++k) {
      const SavedImage& image = gif->SavedImages[k];
      GraphicsControlBlock gcb;
      DGifSavedExtensionToGCB(gif, k, &gcb);
      delays_cs.push_back(gcb.DelayTime);
      const GifImageDesc& d = image.ImageDesc;
      for (int y = 0; y < d.Height; ++y) {
        for (int x = 0; x < d.Width; ++x) {
          const int index = image.RasterBits[y * d.Width + x];
          if (index == gcb.TransparentColor)
            continue;
          screen[static_cast<std::size_t>((d.Top + y) * width + d.Left + x)] = index;
        }
      }
      std::vector<Colour> frame(screen.size());
      const ColorMapObject* map = d.ColorMap != nullptr ? d.ColorMap : gif->SColorMap;
      for (std::size_t i = 0; i < screen.size(); ++i) {
        const GifColorType c = map->Colors[screen[i]];
        frame[i] = {c.Red, c.Green, c.Blue};
      }
      frames.push_back(std::move(frame));
    }
    DGifCloseFile(gif, &error);
  }
  Colour at(std::size_t frame, double x, double y) const {
    return frames[frame][static_cast<std::size_t>(std::floor(y)) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(std::floor(x))];
  }

  int width = 0;
  int height = 0;
  std::vector<int> delays_cs;
  std::vector<std::vector<Colour>> frames;
};

class EpisodeGifTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::NearestUndetectedController controller;
    sim::SimConfig config;
    config.sensor_range_cells = 3;
    episode_ = sim::run_episode(map_, start_, 3, controller, config);
    ASSERT_EQ(episode_.status, sim::EpisodeStatus::kCovered);
  }
  void TearDown() override {
    if (!HasFailure())
      std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_ = magex::testing::make_temp_dir("viz-gif");
  map::GridMap map_ = map::GridMap::from_ascii(kHall);
  Cell start_{1, 1};
  sim::EpisodeResult episode_;
};

TEST_F(EpisodeGifTest, FramesShowTheAgentsWhereTheTimelineSays) {
  GifOptions options;
  options.frames = 12;
  options.pixels_per_cell = 12;
  options.title = "hall: nearest, 3 agents";
  const auto path = dir_ / "episode.gif";
  const GifInfo info = write_episode_gif(path, map_, episode_, 3, start_, options);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(info.bytes, std::filesystem::file_size(path));
  EXPECT_EQ(read_file(path).substr(0, 6), "GIF89a");
  EXPECT_THAT(read_file(path), HasSubstr("NETSCAPE2.0"));  // loops

  const DecodedGif gif(path);
  EXPECT_EQ(gif.width, info.width_px);
  EXPECT_EQ(gif.height, info.height_px);
  ASSERT_EQ(gif.frames.size(), 12u);
  EXPECT_EQ(gif.delays_cs.front(), options.frame_delay_cs);
  EXPECT_EQ(gif.delays_cs.back(), options.final_delay_cs);

  const EpisodeTimeline timeline(map_, episode_, 3);
  const MapPanelLayout& p = info.panel;
  const double disc_px = std::clamp(0.9 * 12 + 1.0, 3.5, 7.0);
  int checked = 0;
  for (std::size_t k = 0; k < gif.frames.size(); ++k) {
    const double t = timeline.end_time() * static_cast<double>(k) / 11.0;
    std::vector<Point> at;
    for (int a = 0; a < 3; ++a)
      at.push_back(timeline.pose(a, t).position);
    for (int a = 0; a < 3; ++a) {
      // The disc drawn last (highest index) covering the centre is the one seen there; skip
      // centres near another disc's rim, where anti-aliasing blends.
      int top = a;
      bool near_rim = false;
      for (int b = 0; b < 3; ++b) {
        if (b == a)
          continue;
        const double d = std::hypot(at[b].x - at[a].x, at[b].y - at[a].y) * 12.0;
        if (d < disc_px - 1.5 && b > top)
          top = b;
        if (d >= disc_px - 1.5 && d <= disc_px + 1.5)
          near_rim = true;
      }
      if (near_rim)
        continue;
      const double x = p.left_px + (at[a].x + 0.5) * 12.0;
      const double y = p.top_px + (at[a].y + 0.5) * 12.0;
      EXPECT_EQ(gif.at(k, x, y), agent_colour(top)) << "frame " << k << " agent " << a;
      ++checked;
    }
  }
  EXPECT_GE(checked, 24);
  // The area detected grows: the first frame has fewer detected cells than the last.
  int detected_first = 0;
  int detected_last = 0;
  for (std::size_t i = 0; i < map_.size(); ++i) {
    const Cell c = map_.cell(i);
    const double x = p.left_px + c.x * 12.0 + 1.0;
    const double y = p.top_px + c.y * 12.0 + 1.0;
    detected_first += gif.at(0, x, y) == kDetectedEarlyColour;
    detected_last += gif.at(11, x, y) == kDetectedEarlyColour;
  }
  EXPECT_LT(detected_first, detected_last / 2);
}

TEST_F(EpisodeGifTest, IsSmallAndTheSameEveryTime) {
  const auto a = dir_ / "a.gif";
  const auto b = dir_ / "b.gif";
  const GifInfo info = write_episode_gif(a, map_, episode_, 3, start_);
  write_episode_gif(b, map_, episode_, 3, start_);
  EXPECT_EQ(read_file(a), read_file(b));
  EXPECT_EQ(info.frames, 100);
  // The automatic scale fits 480 px: 22 cells wide at 21 px per cell.
  EXPECT_DOUBLE_EQ(info.panel.pixels_per_cell, 21.0);
  EXPECT_LT(info.bytes, 2u << 20);
}

TEST_F(EpisodeGifTest, RejectsBadOptions) {
  GifOptions options;
  options.frames = 1;
  try {
    write_episode_gif(dir_ / "x.gif", map_, episode_, 3, start_, options);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames"));
    EXPECT_THAT(e.what(), HasSubstr("[2, 10000]"));
  }
  options = {};
  options.pixels_per_cell = -1;
  EXPECT_THROW(write_episode_gif(dir_ / "x.gif", map_, episode_, 3, start_, options), ConfigError);
  EXPECT_THROW(write_episode_gif(dir_ / "x.gif", map_, episode_, 2, start_), ConfigError);
  EXPECT_THROW(write_episode_gif(dir_ / "no/such/dir/x.gif", map_, episode_, 3, start_),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.gif"));
}

}  // namespace
}  // namespace magex::viz
