// SPDX-License-Identifier: MIT
#include "magex/map/image.hpp"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "map/detail/image_detail.hpp"

namespace magex::map {
namespace {

constexpr std::size_t kPngSignatureBytes = 8;
/// Deflate expands at most 1032 times (258-byte matches in 2 bits), so a PNG cannot hold more
/// image data than this many times its own size.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

std::uint32_t read_be32(const std::string& data, std::size_t offset) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(data[offset])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(data[offset + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(data[offset + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(data[offset + 3]));
}

std::string size_text(std::uint64_t width, std::uint64_t height) {
  return std::to_string(width) + " x " + std::to_string(height) + " pixels";
}

/// Throws for a zero-sized or oversized image.
void check_image_size(const std::string& name, std::uint64_t width, std::uint64_t height,
                      int line = 0) {
  if (width == 0 || height == 0) {
    throw InputError(
        name, "zero-sized image (" + size_text(width, height) + "), expected at least 1 x 1", line);
  }
  const auto limit = static_cast<std::uint64_t>(kMaxImageSide);
  if (width > limit || height > limit) {
    throw InputError(name,
                     "image of " + size_text(width, height) + " exceeds the limit of " +
                         std::to_string(kMaxImageSide) + " pixels a side",
                     line);
  }
  if (width * height > kMaxImagePixels) {
    throw InputError(name,
                     "image of " + size_text(width, height) + " exceeds the limit of " +
                         std::to_string(kMaxImagePixels) + " pixels",
                     line);
  }
}

/// 8-bit luma of an RGB pixel: round(0.299 R + 0.587 G + 0.114 B), exactly, in integers.
std::uint8_t luma(unsigned r, unsigned g, unsigned b) {
  return static_cast<std::uint8_t>((299 * r + 587 * g + 114 * b + 500) / 1000);
}

// ---------------------------------------------------------------------------------------------
// PNG decoding. Everything libpng may longjmp over lives in PngReadState, owned by the caller of
// run_png_decode, so no C++ destructor is ever skipped.

struct PngReadState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t position = 0;
  bool truncated = false;
  bool too_short_for_header = false;  // the declared image cannot fit in the file
  char message[256] = {};
  // Decoded image, 8 bits per sample, `channels` samples per pixel (1 gray, 2 gray+alpha, 3 RGB,
  // 4 RGBA); 16-bit samples keep their high byte.
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;
  std::vector<std::uint8_t> scratch;    // one libpng row, or the whole image when interlaced
  std::vector<png_bytep> row_pointers;  // used when interlaced

  ~PngReadState() {
    if (png != nullptr)
      png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
  }
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  png_longjmp(png, 1);
}

void png_on_warning(png_structp /*png*/, png_const_charp /*message*/) {
  // Ancillary-chunk problems (a bad CRC in a text chunk, an unknown profile) do not affect the
  // pixels; libpng recovers from them, and so do we.
}

void png_on_read(png_structp png, png_bytep out, png_size_t length) {
  auto* state = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (length > state->size - state->position) {
    state->truncated = true;
    png_error(png, "unexpected end of file");
  }
  std::memcpy(out, state->data + state->position, length);
  state->position += length;
}

/// Copies one transformed libpng row into state->pixels, reducing 16-bit samples to their high
/// byte (libpng stores 16-bit samples big-endian).
void store_png_row(PngReadState* state, const png_byte* row, int bit_depth, int y) {
  const std::size_t samples =
      static_cast<std::size_t>(state->width) * static_cast<std::size_t>(state->channels);
  std::uint8_t* out = state->pixels.data() + static_cast<std::size_t>(y) * samples;
  if (bit_depth == 16) {
    for (std::size_t i = 0; i < samples; ++i)
      out[i] = row[2 * i];
  } else {
    std::memcpy(out, row, samples);
  }
}

/// Runs libpng over the state's buffer. Returns false when libpng reported an error (the message
/// is in state->message). Only trivially destructible locals live here, since libpng longjmps.
bool run_png_decode(PngReadState* state) {
  if (setjmp(png_jmpbuf(state->png)))
    return false;
  png_set_read_fn(state->png, state, png_on_read);
  png_set_user_limits(state->png, kMaxImageSide, kMaxImageSide);
  png_read_info(state->png, state->info);

  const png_uint_32 width = png_get_image_width(state->png, state->info);
  const png_uint_32 height = png_get_image_height(state->png, state->info);
  const int color_type = png_get_color_type(state->png, state->info);
  const int bit_depth = png_get_bit_depth(state->png, state->info);
  if (color_type == PNG_COLOR_TYPE_PALETTE)
    png_set_palette_to_rgb(state->png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) {
    png_set_expand_gray_1_2_4_to_8(state->png);
  }
  if (png_get_valid(state->png, state->info, PNG_INFO_tRNS) != 0)
    png_set_tRNS_to_alpha(state->png);
  // Refuse before allocating for it an image the file is too short to hold, whatever it is
  // compressed with (a few bytes of header could otherwise claim gigabytes).
  const std::uint64_t image_bits = static_cast<std::uint64_t>(width) * height *
                                   png_get_channels(state->png, state->info) *
                                   static_cast<std::uint64_t>(bit_depth);
  if ((image_bits + 7) / 8 > kMaxDeflateRatio * state->size) {
    state->too_short_for_header = true;
    return false;
  }
  const int passes = png_set_interlace_handling(state->png);
  png_read_update_info(state->png, state->info);

  state->width = static_cast<int>(width);
  state->height = static_cast<int>(height);
  state->channels = png_get_channels(state->png, state->info);
  const int out_depth = png_get_bit_depth(state->png, state->info);
  const std::size_t row_bytes = png_get_rowbytes(state->png, state->info);
  state->pixels.resize(static_cast<std::size_t>(width) * height *
                       static_cast<std::size_t>(state->channels));
  if (passes > 1) {
    state->scratch.resize(row_bytes * height);
    state->row_pointers.resize(height);
    for (png_uint_32 y = 0; y < height; ++y)
      state->row_pointers[y] = &state->scratch[y * row_bytes];
    png_read_image(state->png, state->row_pointers.data());
    for (png_uint_32 y = 0; y < height; ++y) {
      store_png_row(state, state->row_pointers[y], out_depth, static_cast<int>(y));
    }
  } else {
    state->scratch.resize(row_bytes);
    for (png_uint_32 y = 0; y < height; ++y) {
      png_read_row(state->png, state->scratch.data(), nullptr);
      store_png_row(state, state->scratch.data(), out_depth, static_cast<int>(y));
    }
  }
  png_read_end(state->png, nullptr);
  return true;
}

/// Decodes PNG bytes into 8-bit samples of 1 to 4 channels. Throws InputError naming `name`.
void decode_png(const std::string& name, const std::string& data, PngReadState& state) {
  if (data.size() < kPngSignatureBytes ||
      png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, kPngSignatureBytes) != 0) {
    throw InputError(name, "not a PNG image (no PNG signature)");
  }
  // Check the header ourselves so a zero-sized or huge image gets a plain message.
  if (data.size() < 24) {
    throw InputError(name, "truncated png: the file ends after " + std::to_string(data.size()) +
                               " bytes, inside the header");
  }
  if (data.compare(12, 4, "IHDR") != 0) {
    throw InputError(name, "corrupt png: first chunk is not IHDR");
  }
  check_image_size(name, read_be32(data, 16), read_be32(data, 20));

  state.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, png_on_error, png_on_warning);
  MAGEX_CHECK(state.png != nullptr);
  state.info = png_create_info_struct(state.png);
  MAGEX_CHECK(state.info != nullptr);
  state.data = reinterpret_cast<const unsigned char*>(data.data());
  state.size = data.size();
  if (!run_png_decode(&state)) {
    if (state.too_short_for_header) {
      throw InputError(name, "truncated png: the header declares " +
                                 size_text(read_be32(data, 16), read_be32(data, 20)) +
                                 ", more image data than a file of " + std::to_string(data.size()) +
                                 " bytes can hold");
    }
    if (state.truncated) {
      throw InputError(name, "truncated png: the file ends after " + std::to_string(data.size()) +
                                 " bytes, before the image is complete");
    }
    std::string message = state.message;
    if (!message.empty())
      message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
    throw InputError(name, "corrupt png: " + message);
  }
}

GrayImage png_to_gray(const PngReadState& state) {
  GrayImage image;
  image.width = state.width;
  image.height = state.height;
  const std::size_t count = static_cast<std::size_t>(state.width) * state.height;
  image.pixels.resize(count);
  const std::uint8_t* in = state.pixels.data();
  const auto channels = static_cast<std::size_t>(state.channels);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* p = in + i * channels;
    image.pixels[i] = channels >= 3 ? luma(p[0], p[1], p[2]) : p[0];
  }
  return image;
}

RgbImage png_to_rgb(const PngReadState& state) {
  RgbImage image;
  image.width = state.width;
  image.height = state.height;
  const std::size_t count = static_cast<std::size_t>(state.width) * state.height;
  image.pixels.resize(count * 3);
  const std::uint8_t* in = state.pixels.data();
  const auto channels = static_cast<std::size_t>(state.channels);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* p = in + i * channels;
    for (std::size_t k = 0; k < 3; ++k)
      image.pixels[i * 3 + k] = channels >= 3 ? p[k] : p[0];
  }
  return image;
}

// ---------------------------------------------------------------------------------------------
// PGM (netpbm P2 and P5).

class PgmParser {
 public:
  PgmParser(const std::string& name, const std::string& data) : name_(name), data_(data) {}

  GrayImage parse() {
    if (data_.size() < 2 || data_[0] != 'P' || (data_[1] != '2' && data_[1] != '5')) {
      throw InputError(name_, "not a PGM image (expected 'P2' or 'P5' at the start)", 1);
    }
    const bool binary = data_[1] == '5';
    position_ = 2;
    if (position_ < data_.size() && !is_space(data_[position_]) && data_[position_] != '#') {
      throw InputError(name_, "expected white space after the magic number", 1);
    }
    const std::uint64_t width = header_number("width");
    const std::uint64_t height = header_number("height");
    const std::uint64_t maxval = header_number("max gray value");
    if (maxval < 1 || maxval > 65535) {
      throw InputError(name_, "expected max gray value 1..65535, found " + std::to_string(maxval),
                       line_);
    }
    check_image_size(name_, width, height, line_);
    GrayImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    const std::size_t count = static_cast<std::size_t>(width * height);
    const auto scale = [maxval](std::uint64_t v) {
      return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
    };
    if (binary) {
      // Exactly one white-space byte separates the header from the samples.
      if (position_ >= data_.size() || !is_space(data_[position_])) {
        throw InputError(name_, "expected one white-space byte after the max gray value", line_);
      }
      ++position_;
      const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
      const std::size_t available = (data_.size() - position_) / bytes_per_sample;
      if (available < count) {
        throw InputError(name_, "truncated pgm data: found " + std::to_string(available) + " of " +
                                    std::to_string(count) + " samples");
      }
      image.pixels.resize(count);
      const auto* bytes = reinterpret_cast<const unsigned char*>(data_.data()) + position_;
      for (std::size_t i = 0; i < count; ++i) {
        const std::uint64_t v =
            bytes_per_sample == 2
                ? (static_cast<std::uint64_t>(bytes[2 * i]) << 8) | bytes[2 * i + 1]
                : bytes[i];
        if (v > maxval)
          throw sample_error(i, v, maxval);
        image.pixels[i] = scale(v);
      }
    } else {
      // Each sample takes at least two bytes (a digit and a separator), so the file bounds the
      // allocation, not the header.
      image.pixels.reserve(std::min(count, (data_.size() - position_) / 2 + 1));
      for (std::size_t i = 0; i < count; ++i) {
        skip_space_and_comments();
        if (position_ >= data_.size()) {
          throw InputError(name_, "truncated pgm data: found " + std::to_string(i) + " of " +
                                      std::to_string(count) + " samples");
        }
        const int line = line_;
        const std::uint64_t v = number("sample");
        if (v > maxval) {
          throw InputError(name_,
                           "sample " + std::to_string(v) + " exceeds the max gray value " +
                               std::to_string(maxval),
                           line);
        }
        image.pixels.push_back(scale(v));
      }
    }
    return image;
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }

  InputError sample_error(std::size_t index, std::uint64_t value, std::uint64_t maxval) const {
    return InputError(name_, "sample " + std::to_string(index) + " is " + std::to_string(value) +
                                 ", larger than the max gray value " + std::to_string(maxval));
  }

  void skip_space_and_comments() {
    while (position_ < data_.size()) {
      const char c = data_[position_];
      if (c == '#') {
        while (position_ < data_.size() && data_[position_] != '\n')
          ++position_;
      } else if (is_space(c)) {
        if (c == '\n')
          ++line_;
        ++position_;
      } else {
        break;
      }
    }
  }

  std::uint64_t header_number(const char* what) {
    skip_space_and_comments();
    if (position_ >= data_.size()) {
      throw InputError(name_, std::string("truncated pgm header: expected the ") + what, line_);
    }
    return number(what);
  }

  std::uint64_t number(const char* what) {
    const std::size_t start = position_;
    std::uint64_t value = 0;
    while (position_ < data_.size() && data_[position_] >= '0' && data_[position_] <= '9') {
      value = value * 10 + static_cast<std::uint64_t>(data_[position_] - '0');
      if (value > (1ull << 40)) {
        throw InputError(name_, std::string("expected the ") + what + ", found a number too large",
                         line_);
      }
      ++position_;
    }
    if (position_ == start) {
      const char c = data_[position_];
      const std::string found = (c >= 33 && c <= 126)
                                    ? "'" + std::string(1, c) + "'"
                                    : "byte " + std::to_string(static_cast<unsigned char>(c));
      throw InputError(name_,
                       std::string("expected the ") + what + " (a decimal number), found " + found,
                       line_);
    }
    return value;
  }

  const std::string& name_;
  const std::string& data_;
  std::size_t position_ = 0;
  int line_ = 1;
};

// ---------------------------------------------------------------------------------------------
// PNG encoding into memory.

struct PngWriteState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::string out;
  char message[256] = {};
  ~PngWriteState() {
    if (png != nullptr)
      png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
  }
};

void png_on_write_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  png_longjmp(png, 1);
}

void png_on_write(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  state->out.append(reinterpret_cast<const char*>(data), length);
}

void png_on_flush(png_structp /*png*/) {}

bool run_png_encode(PngWriteState* state, int width, int height, int color_type,
                    const std::uint8_t* pixels, std::size_t row_bytes) {
  if (setjmp(png_jmpbuf(state->png)))
    return false;
  png_set_write_fn(state->png, state, png_on_write, png_on_flush);
  png_set_IHDR(state->png, state->info, static_cast<png_uint_32>(width),
               static_cast<png_uint_32>(height), 8, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(state->png, state->info);
  for (int y = 0; y < height; ++y) {
    png_write_row(state->png, pixels + static_cast<std::size_t>(y) * row_bytes);
  }
  png_write_end(state->png, nullptr);
  return true;
}

void write_png(const std::filesystem::path& path, int width, int height, int channels,
               const std::vector<std::uint8_t>& pixels) {
  MAGEX_CHECK(width > 0 && height > 0);
  MAGEX_CHECK_EQ(pixels.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                                    static_cast<std::size_t>(channels));
  PngWriteState state;
  state.png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_on_write_error, png_on_warning);
  MAGEX_CHECK(state.png != nullptr);
  state.info = png_create_info_struct(state.png);
  MAGEX_CHECK(state.info != nullptr);
  // Reserve the worst case up front so appending never reallocates inside libpng's frames.
  state.out.reserve(pixels.size() + pixels.size() / 64 + static_cast<std::size_t>(height) + 4096);
  const int color_type = channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB;
  if (!run_png_encode(&state, width, height, color_type, pixels.data(),
                      static_cast<std::size_t>(width) * static_cast<std::size_t>(channels))) {
    throw InputError(path.string(), std::string("cannot encode png: ") + state.message);
  }
  write_file_atomic(path, state.out);
}

}  // namespace

namespace detail {

bool looks_like_png(std::string_view data) {
  return data.size() >= kPngSignatureBytes &&
         png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, kPngSignatureBytes) == 0;
}

bool looks_like_pgm(std::string_view data) {
  return data.size() >= 2 && data[0] == 'P' && (data[1] == '2' || data[1] == '5');
}

GrayImage decode_png_gray(const std::string& name, const std::string& data) {
  PngReadState state;
  decode_png(name, data, state);
  return png_to_gray(state);
}

RgbImage decode_png_rgb(const std::string& name, const std::string& data) {
  PngReadState state;
  decode_png(name, data, state);
  return png_to_rgb(state);
}

GrayImage decode_pgm(const std::string& name, const std::string& data) {
  return PgmParser(name, data).parse();
}

GrayImage decode_gray_image(const std::string& name, const std::string& data) {
  if (looks_like_png(data))
    return decode_png_gray(name, data);
  if (looks_like_pgm(data))
    return decode_pgm(name, data);
  if (data.empty())
    throw InputError(name, "empty file, expected a PNG or PGM image");
  throw InputError(name,
                   "not a PNG or PGM image (unrecognised first bytes), expected a PNG "
                   "signature or 'P2'/'P5'");
}

}  // namespace detail

GrayImage read_png_gray(const std::filesystem::path& path) {
  return detail::decode_png_gray(path.string(), read_file(path));
}

RgbImage read_png_rgb(const std::filesystem::path& path) {
  return detail::decode_png_rgb(path.string(), read_file(path));
}

GrayImage read_pgm(const std::filesystem::path& path) {
  return detail::decode_pgm(path.string(), read_file(path));
}

GrayImage read_gray_image(const std::filesystem::path& path) {
  return detail::decode_gray_image(path.string(), read_file(path));
}

void write_png_gray(const std::filesystem::path& path, const GrayImage& image) {
  write_png(path, image.width, image.height, 1, image.pixels);
}

void write_png_rgb(const std::filesystem::path& path, const RgbImage& image) {
  write_png(path, image.width, image.height, 3, image.pixels);
}

void write_pgm(const std::filesystem::path& path, const GrayImage& image) {
  MAGEX_CHECK(image.width > 0 && image.height > 0);
  MAGEX_CHECK_EQ(image.pixels.size(),
                 static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  std::string out =
      "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  write_file_atomic(path, out);
}

}  // namespace magex::map
