// Test helper: `neckdyn run` of a deck into a fresh folder under the temp directory, as the CLI
// does (one thread, quiet); the run must terminate normally.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "neckdyn/run/run.hpp"

namespace ver {

inline std::filesystem::path run_into_temp(const std::filesystem::path& deck, const std::string& folder) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / folder;
  std::filesystem::remove_all(out);
  neckdyn::RunConfig cfg;
  cfg.deck = deck.string();
  cfg.out_dir = out.string();
  cfg.threads = 1;
  cfg.quiet = true;
  EXPECT_EQ(neckdyn::run_deck_command(cfg), 0) << deck;
  return out;
}

}  // namespace ver
