#include "burrow/core/state_history.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "burrow/core/angles.hpp"

namespace burrow {

std::string_view toString(StateLookupError error) {
  switch (error) {
    case StateLookupError::Empty:
      return "no state recorded";
    case StateLookupError::TooOld:
      return "query older than the state history";
    case StateLookupError::TooNew:
      return "query newer than the latest state";
    case StateLookupError::Gap:
      return "gap in the state history at the query time";
    case StateLookupError::NonFinite:
      return "query time is not finite";
  }
  return "unknown";
}

std::string_view toString(StatePushResult result) {
  switch (result) {
    case StatePushResult::Accepted:
      return "accepted";
    case StatePushResult::OutOfOrder:
      return "stamp not after the newest state";
    case StatePushResult::NonFinite:
      return "state has non-finite fields";
  }
  return "unknown";
}

void StateHistoryParams::validate() const {
  auto check = [](bool ok, const char* field, double value) {
    if (!ok) {
      throw std::invalid_argument(std::string("state_history.") + field + " must be > 0, got " +
                                  std::to_string(value));
    }
  };
  check(std::isfinite(max_age_s) && max_age_s > 0.0, "max_age_s", max_age_s);
  check(std::isfinite(max_gap_s) && max_gap_s > 0.0, "max_gap_s", max_gap_s);
  check(std::isfinite(max_extrapolation_s) && max_extrapolation_s >= 0.0, "max_extrapolation_s",
        max_extrapolation_s);
  check(max_states > 1, "max_states", static_cast<double>(max_states));
}

StateHistory::StateHistory(StateHistoryParams params) : params_(params) { params_.validate(); }

StatePushResult StateHistory::push(const State& state) {
  if (!state.isFinite()) {
    return StatePushResult::NonFinite;
  }
  if (!states_.empty() && state.stamp <= states_.back().stamp) {
    return StatePushResult::OutOfOrder;
  }
  states_.push_back(state);
  const double oldest_kept = state.stamp - params_.max_age_s;
  while (states_.size() > params_.max_states ||
         (states_.size() > 2 && states_[1].stamp < oldest_kept)) {
    states_.pop_front();
  }
  return StatePushResult::Accepted;
}

std::expected<State, StateLookupError> StateHistory::latest() const {
  if (states_.empty()) {
    return std::unexpected(StateLookupError::Empty);
  }
  return states_.back();
}

std::expected<State, StateLookupError> StateHistory::lookup(double stamp) const {
  if (!std::isfinite(stamp)) {
    return std::unexpected(StateLookupError::NonFinite);
  }
  if (states_.empty()) {
    return std::unexpected(StateLookupError::Empty);
  }
  if (stamp < states_.front().stamp) {
    return std::unexpected(StateLookupError::TooOld);
  }
  if (stamp >= states_.back().stamp) {
    if (stamp - states_.back().stamp > params_.max_extrapolation_s) {
      return std::unexpected(StateLookupError::TooNew);
    }
    State s = states_.back();
    s.stamp = stamp;
    return s;
  }
  const auto upper = std::upper_bound(states_.begin(), states_.end(), stamp,
                                      [](double t, const State& s) { return t < s.stamp; });
  const State& b = *upper;
  const State& a = *(upper - 1);
  if (b.stamp - a.stamp > params_.max_gap_s) {
    return std::unexpected(StateLookupError::Gap);
  }
  return interpolate(a, b, stamp);
}

State interpolate(const State& a, const State& b, double stamp) {
  const double span = b.stamp - a.stamp;
  const double alpha = span > 0.0 ? (stamp - a.stamp) / span : 0.0;
  State s;
  s.stamp = stamp;
  s.position = a.position + alpha * (b.position - a.position);
  s.velocity = a.velocity + alpha * (b.velocity - a.velocity);
  s.acceleration = a.acceleration + alpha * (b.acceleration - a.acceleration);
  s.yaw_rate = a.yaw_rate + alpha * (b.yaw_rate - a.yaw_rate);
  s.roll = wrapAngle(a.roll + alpha * angleDifference(b.roll, a.roll));
  s.pitch = wrapAngle(a.pitch + alpha * angleDifference(b.pitch, a.pitch));
  s.yaw = wrapAngle(a.yaw + alpha * angleDifference(b.yaw, a.yaw));
  return s;
}

}  // namespace burrow
