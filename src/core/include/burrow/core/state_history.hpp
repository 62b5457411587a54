#pragma once
/// @file
/// Time-indexed state buffer: the state at a cloud's timestamp (thesis §6.3.1 "Warping Ceiling").

#include <cstddef>
#include <deque>
#include <expected>
#include <string_view>

#include "burrow/core/state.hpp"

namespace burrow {

/// Why a state could not be looked up.
enum class StateLookupError {
  Empty,      ///< no state recorded yet
  TooOld,     ///< the query is before the oldest stored state
  TooNew,     ///< the query is after the newest state by more than the extrapolation limit
  Gap,        ///< the two bracketing states are further apart than the allowed gap
  NonFinite,  ///< the query time is NaN or infinite
};

/// Result of StateHistory::push.
enum class StatePushResult {
  Accepted,
  OutOfOrder,  ///< stamp not later than the newest stored state: rejected
  NonFinite,   ///< a field is NaN or infinite: rejected
};

std::string_view toString(StateLookupError error);
std::string_view toString(StatePushResult result);

/// Parameters of StateHistory.
struct StateHistoryParams {
  double max_age_s{2.0};            ///< states older than newest - max_age are dropped [s]
  double max_gap_s{0.25};           ///< largest interval to interpolate over [s]
  double max_extrapolation_s{0.05}; ///< a query this far past the newest state returns the newest [s]
  std::size_t max_states{4096};     ///< hard bound on memory

  /// @throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Buffer of states sorted by stamp. Not thread safe; one writer and reader at a time.
class StateHistory {
 public:
  explicit StateHistory(StateHistoryParams params = {});

  /// Appends a state. Stamps must strictly increase; anything else is rejected, not reordered.
  StatePushResult push(const State& state);

  /// State at `stamp` [s]: linear interpolation of position, velocity, acceleration and yaw rate;
  /// shortest-arc interpolation of roll, pitch and yaw.
  [[nodiscard]] std::expected<State, StateLookupError> lookup(double stamp) const;

  /// Newest state, or Empty.
  [[nodiscard]] std::expected<State, StateLookupError> latest() const;

  void clear() { states_.clear(); }
  [[nodiscard]] std::size_t size() const { return states_.size(); }
  [[nodiscard]] bool empty() const { return states_.empty(); }
  [[nodiscard]] const StateHistoryParams& params() const { return params_; }

 private:
  StateHistoryParams params_;
  std::deque<State> states_;
};

/// Linear interpolation between two states at `stamp` (0 <= alpha <= 1 is not required).
State interpolate(const State& a, const State& b, double stamp);

}  // namespace burrow
