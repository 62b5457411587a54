#pragma once
/// @file
/// Per-cycle decision trace of a simulator run (`burrow sim --trace DIR`): one CSV row per
/// planning cycle with the true pose, the planner's status and reason, the selected primitive
/// and the counts per class, so a run that got stuck or turned back can be read cycle by cycle.

#include <filesystem>
#include <fstream>
#include <string>

#include "burrow/scenario/runner.hpp"

namespace burrow::scenario {

/// Writes the trace of one run to a CSV file (header first; columns in docs/scenarios.md).
/// Angles in degrees, positions in the world frame [m].
class CycleTraceWriter final : public RunObserver {
 public:
  /// Opens (truncates) `path`. @throws std::runtime_error naming the path when it cannot.
  explicit CycleTraceWriter(const std::filesystem::path& path);

  void onCycle(const CycleView& view) override;
  void onFinished(const RunResult& result) override;

  /// The CSV header line (without the newline).
  [[nodiscard]] static std::string header();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace burrow::scenario
