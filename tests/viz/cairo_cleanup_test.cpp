// SPDX-License-Identifier: MIT
// Releases cairo's and fontconfig's process-wide caches after the viz tests, so that the leak
// checker of the debug-asan preset reports only leaks of ours, not the font caches that cairo
// keeps for the life of the process by design.
#include <cairo.h>
#include <dlfcn.h>
#include <gtest/gtest.h>

namespace magex::viz {
namespace {

class CairoCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    cairo_debug_reset_static_data();
    // fontconfig is loaded as cairo's dependency but not linked directly, so look FcFini up.
    using FcFiniFn = void (*)();
    if (void* symbol = ::dlsym(RTLD_DEFAULT, "FcFini"); symbol != nullptr) {
      reinterpret_cast<FcFiniFn>(symbol)();
    }
  }
};

[[maybe_unused]] ::testing::Environment* const kCairoCleanup =
    ::testing::AddGlobalTestEnvironment(new CairoCleanup);

TEST(CairoCleanup, CairoIsUsableAfterAResetOfItsCaches) {
  // The environment resets cairo's static data; this checks cairo still works after a reset, so
  // a test that runs after another one in the same process is safe.
  cairo_debug_reset_static_data();
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 8, 8);
  cairo_t* cr = cairo_create(surface);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, "x", &extents);
  EXPECT_GT(extents.x_advance, 0.0);
  EXPECT_EQ(cairo_status(cr), CAIRO_STATUS_SUCCESS);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
}

}  // namespace
}  // namespace magex::viz
