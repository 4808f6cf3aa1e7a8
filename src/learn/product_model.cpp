// SPDX-License-Identifier: MIT
#include "magex/learn/product_model.hpp"

#include <string>
#include <system_error>

#include "magex/core/error.hpp"

#ifndef MAGEX_SOURCE_DIR
#define MAGEX_SOURCE_DIR ""
#endif

namespace magex::learn {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModelName = "magdqn.json";

}  // namespace

std::vector<fs::path> product_model_candidates() {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !self.empty()) {
    const fs::path dir = self.parent_path();
    out.push_back(dir.parent_path() / "share" / "magex" / "models" / kModelName);
    out.push_back(dir / "models" / kModelName);
  }
  const fs::path source(MAGEX_SOURCE_DIR);
  if (!source.empty())
    out.push_back(source / "models" / kModelName);
  return out;
}

fs::path find_product_model(std::span<const fs::path> candidates) {
  std::string looked;
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec))
      return p;
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw ConfigError(
      "planner 'magdqn' was given no --model and the product model " + std::string(kModelName) +
      " was not found (looked in: " + (looked.empty() ? std::string("nowhere") : looked) +
      "); give a model file with --model PATH");
}

fs::path product_model_path() {
  const std::vector<fs::path> candidates = product_model_candidates();
  return find_product_model(candidates);
}

}  // namespace magex::learn
