#include <array>
#include <string_view>
#include <utility>

#include "burrow/core/frames.hpp"
#include "burrow/core/modes.hpp"

namespace burrow {
namespace {

template <typename E, std::size_t N>
std::optional<E> parseFrom(const std::array<std::pair<std::string_view, E>, N>& table,
                           std::string_view text) {
  for (const auto& [name, value] : table) {
    if (name == text) {
      return value;
    }
  }
  return std::nullopt;
}

template <typename E, std::size_t N>
std::string_view nameOf(const std::array<std::pair<std::string_view, E>, N>& table, E value) {
  for (const auto& [name, v] : table) {
    if (v == value) {
      return name;
    }
  }
  return "unknown";
}

constexpr std::array<std::pair<std::string_view, Frame>, 4> kFrames{{
    {"sensor", Frame::Sensor},
    {"body", Frame::Body},
    {"gravity_aligned_body", Frame::GravityAlignedBody},
    {"odometry", Frame::Odometry},
}};
constexpr std::array<std::pair<std::string_view, ZFrame>, 4> kZFrames{{
    {"odometry", ZFrame::Odometry},
    {"body", ZFrame::Body},
    {"ground", ZFrame::Ground},
    {"ceiling", ZFrame::Ceiling},
}};
constexpr std::array<std::pair<std::string_view, MobilityMode>, 2> kMobility{{
    {"ground", MobilityMode::Ground},
    {"aerial", MobilityMode::Aerial},
}};
constexpr std::array<std::pair<std::string_view, ControlMode>, 2> kControl{{
    {"position", ControlMode::Position},
    {"velocity", ControlMode::Velocity},
}};
constexpr std::array<std::pair<std::string_view, PlannerStatus>, 3> kStatus{{
    {"waiting", PlannerStatus::Waiting},
    {"running", PlannerStatus::Running},
    {"stuck", PlannerStatus::Stuck},
}};

}  // namespace

std::string_view toString(Frame frame) { return nameOf(kFrames, frame); }
std::string_view toString(ZFrame frame) { return nameOf(kZFrames, frame); }
std::string_view toString(MobilityMode mode) { return nameOf(kMobility, mode); }
std::string_view toString(ControlMode mode) { return nameOf(kControl, mode); }
std::string_view toString(PlannerStatus status) { return nameOf(kStatus, status); }

std::optional<Frame> parseFrame(std::string_view text) {
  if (text == "body_gravity_aligned") {
    return Frame::GravityAlignedBody;
  }
  return parseFrom(kFrames, text);
}
std::optional<ZFrame> parseZFrame(std::string_view text) { return parseFrom(kZFrames, text); }
std::optional<MobilityMode> parseMobilityMode(std::string_view text) {
  return parseFrom(kMobility, text);
}
std::optional<ControlMode> parseControlMode(std::string_view text) {
  return parseFrom(kControl, text);
}

}  // namespace burrow
