#include "burrow/scenario/scenario.hpp"

#include <array>
#include <cmath>
#include <set>
#include <sstream>

#include "burrow/core/error.hpp"
#include "burrow/core/validation.hpp"
#include "burrow/sim/mesh.hpp"

namespace burrow::scenario {
namespace {

constexpr std::array<std::string_view, 7> kStatusNames{
    "not testing", "incomplete", "in progress", "stuck", "collided", "successful", "timeout"};

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

[[noreturn]] void fail(const ScenarioEnvironment& env, const std::string& problem) {
  throw ConfigError(env.origin + ": environments[" + env.name + "]: " + problem);
}

void requireFinite(const ScenarioEnvironment& env, const char* what, const Vec3& v) {
  if (!v.allFinite()) {
    std::ostringstream s;
    s << what << " must be finite (got [" << v.x() << ", " << v.y() << ", " << v.z() << "])";
    fail(env, s.str());
  }
}

}  // namespace

std::string_view toString(Status status) {
  return kStatusNames.at(static_cast<std::size_t>(status));
}

std::optional<Status> parseStatus(std::string_view text) {
  std::string t(text);
  for (char& c : t) {
    if (c == '_') {
      c = ' ';
    }
  }
  for (std::size_t i = 0; i < kStatusNames.size(); ++i) {
    if (t == kStatusNames[i]) {
      return static_cast<Status>(i);
    }
  }
  return std::nullopt;
}

bool isTerminal(Status status) {
  return status == Status::Stuck || status == Status::Collided || status == Status::Successful ||
         status == Status::Timeout;
}

std::vector<std::string> generatorTypeNames() {
  return {"corridor",       "corner",      "curve",        "sinusoid_maze", "vertical_sinusoid",
          "junction",       "multi_path",  "rough_tunnel", "dusty_tunnel",  "barrier_tunnel",
          "rock_field",     "low_ceiling", "step_up_down", "ramp",          "gravel_bumps",
          "vertical_shaft", "pole_field",  "cave",         "cave_family",   "tunnel_network",
          "tunnel_network_family"};
}

std::optional<GeneratorParams> defaultGeneratorParams(std::string_view type) {
  if (type == "corridor") return sim::CorridorParams{};
  if (type == "corner") return sim::CornerParams{};
  if (type == "curve") return sim::CurveParams{};
  if (type == "sinusoid_maze") return sim::SinusoidMazeParams{};
  if (type == "vertical_sinusoid") return sim::VerticalSinusoidParams{};
  if (type == "junction") return sim::JunctionParams{};
  if (type == "multi_path") return sim::MultiPathParams{};
  if (type == "rough_tunnel") return sim::RoughTunnelParams{};
  if (type == "dusty_tunnel") return sim::DustyTunnelParams{};
  if (type == "barrier_tunnel") return sim::BarrierTunnelParams{};
  if (type == "rock_field") return sim::RockFieldParams{};
  if (type == "low_ceiling") return sim::LowCeilingParams{};
  if (type == "step_up_down") return sim::StepParams{};
  if (type == "ramp") return sim::RampParams{};
  if (type == "gravel_bumps") return sim::GravelBumpsParams{};
  if (type == "vertical_shaft") return sim::VerticalShaftParams{};
  if (type == "pole_field") return sim::PoleFieldParams{};
  if (type == "cave") return sim::CaveParams{};
  if (type == "cave_family") return sim::CaveFamilyParams{};
  if (type == "tunnel_network") return sim::TunnelNetworkParams{};
  if (type == "tunnel_network_family") return TunnelNetworkFamilyParams{};
  return std::nullopt;
}

std::string_view generatorTypeName(const GeneratorParams& params) {
  static const auto names = generatorTypeNames();
  return names.at(params.index());
}

sim::Environment generate(const GeneratorParams& params) {
  return std::visit(
      Overloaded{
          [](const sim::CorridorParams& p) { return sim::corridor(p); },
          [](const sim::CornerParams& p) { return sim::corner(p); },
          [](const sim::CurveParams& p) { return sim::curve(p); },
          [](const sim::SinusoidMazeParams& p) { return sim::sinusoidMaze(p); },
          [](const sim::VerticalSinusoidParams& p) { return sim::verticalSinusoid(p); },
          [](const sim::JunctionParams& p) { return sim::junction(p); },
          [](const sim::MultiPathParams& p) { return sim::multiPath(p); },
          [](const sim::RoughTunnelParams& p) { return sim::roughTunnel(p); },
          [](const sim::DustyTunnelParams& p) { return sim::dustyTunnel(p); },
          [](const sim::BarrierTunnelParams& p) { return sim::barrierTunnel(p); },
          [](const sim::RockFieldParams& p) { return sim::rockField(p); },
          [](const sim::LowCeilingParams& p) { return sim::lowCeiling(p); },
          [](const sim::StepParams& p) { return sim::stepUpDown(p); },
          [](const sim::RampParams& p) { return sim::ramp(p); },
          [](const sim::GravelBumpsParams& p) { return sim::gravelBumps(p); },
          [](const sim::VerticalShaftParams& p) { return sim::verticalShaft(p); },
          [](const sim::PoleFieldParams& p) { return sim::poleField(p); },
          [](const sim::CaveParams& p) { return sim::cave(p); },
          [](const sim::CaveFamilyParams& p) { return sim::caveFamily(p); },
          [](const sim::TunnelNetworkParams& p) { return sim::tunnelNetwork(p).environment; },
          [](const TunnelNetworkFamilyParams& p) {
            return sim::tunnelNetwork(sim::tunnelNetworkFamilyParams(p.seed)).environment;
          },
      },
      params);
}

std::optional<sim::TunnelNetworkParams> tunnelNetworkParamsOf(const GeneratorParams& params) {
  if (const auto* p = std::get_if<sim::TunnelNetworkParams>(&params)) {
    return *p;
  }
  if (const auto* p = std::get_if<TunnelNetworkFamilyParams>(&params)) {
    return sim::tunnelNetworkFamilyParams(p->seed);
  }
  return std::nullopt;
}

std::string_view toString(EstimationSource source) {
  return source == EstimationSource::Ekf ? "ekf" : "truth";
}

void EstimationSetup::validate(std::string_view prefix) const {
  const std::string base(prefix);
  imu.validate(base + ".imu");
  encoders.validate(base + ".encoders");
  filter.validate(base + ".filter");
  validation::requireNonNegative(prefix, "output_time_constant_s", output_time_constant_s);
}

std::string_view toString(ExploreStrategy strategy) {
  switch (strategy) {
    case ExploreStrategy::FrontierScore:
      return "frontier_score";
    case ExploreStrategy::NearestFrontier:
      return "nearest_frontier";
    case ExploreStrategy::WallFollowing:
      return "wall_following";
  }
  return "unknown";
}

std::optional<ExploreStrategy> parseExploreStrategy(std::string_view text) {
  for (const auto s : {ExploreStrategy::FrontierScore, ExploreStrategy::NearestFrontier,
                       ExploreStrategy::WallFollowing}) {
    if (text == toString(s)) {
      return s;
    }
  }
  return std::nullopt;
}

void ExploreSetup::validate() const {
  if (base && !base->allFinite()) {
    throw ConfigError("explore.base must be finite");
  }
  battery.validate();
  const auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw ConfigError(std::string("explore.") + name + " must be > 0 (got " +
                        std::to_string(v) + ")");
    }
  };
  positive("waypoint_lookahead_m", waypoint_lookahead_m);
  positive("mission_lookahead_m", mission_lookahead_m);
  if (time_limit_s) {
    positive("time_limit_s", *time_limit_s);
  }
  positive("stuck_s", stuck_s);
  positive("goal_timeout_s", goal_timeout_s);
  positive("volume_sample_s", volume_sample_s);
  positive("centreline_sample_m", centreline_sample_m);
  if (!(insert_period_s >= 0.0) || !std::isfinite(insert_period_s)) {
    throw ConfigError("explore.insert_period_s must be >= 0 (got " +
                      std::to_string(insert_period_s) + ")");
  }
}

std::string_view toString(RunMode mode) {
  switch (mode) {
    case RunMode::Ground:
      return "ground";
    case RunMode::Aerial:
      return "aerial";
    case RunMode::Hybrid:
      return "hybrid";
  }
  return "unknown";
}

std::optional<RunMode> parseRunMode(std::string_view text) {
  for (const RunMode m : kRunModes) {
    if (text == toString(m)) {
      return m;
    }
  }
  return std::nullopt;
}

Status ScenarioEnvironment::expectedIn(RunMode mode) const {
  const auto it = expected.find(mode);
  return it == expected.end() ? expected_default : it->second;
}

void SimOptions::validate() const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || dt_s > 0.1) {
    throw ConfigError("sim.dt_s must be in (0, 0.1] (got " + std::to_string(dt_s) + ")");
  }
  if (!(trajectory_sample_s > 0.0) || !std::isfinite(trajectory_sample_s)) {
    throw ConfigError("sim.trajectory_sample_s must be > 0 (got " +
                      std::to_string(trajectory_sample_s) + ")");
  }
  if (!(clearance_sensor_range_m > 0.0) || !std::isfinite(clearance_sensor_range_m)) {
    throw ConfigError("sim.clearance_sensor_range_m must be > 0 (got " +
                      std::to_string(clearance_sensor_range_m) + ")");
  }
}

std::uint64_t deriveSeed(std::uint64_t suite_seed, std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return splitmix64(splitmix64(suite_seed) ^ h);
}

namespace {

std::shared_ptr<sim::Environment> buildEnvironment(const ScenarioEnvironment& spec,
                                                   std::uint64_t suite_seed) {
  auto env = std::make_shared<sim::Environment>();
  const std::uint64_t seed = spec.seed.value_or(deriveSeed(suite_seed, "geometry/" + spec.name));
  switch (spec.source.kind) {
    case EnvironmentSource::Kind::Builtin: {
      auto made = sim::makeBuiltinEnvironment(spec.source.builtin, seed);
      if (!made) {
        fail(spec, "builtin: " + made.error());
      }
      *env = std::move(*made);
      break;
    }
    case EnvironmentSource::Kind::Generator: {
      if (!spec.source.generator) {
        fail(spec, "generator: no parameters");
      }
      try {
        *env = generate(*spec.source.generator);
      } catch (const ConfigError& e) {
        fail(spec, std::string("generator: ") + e.what());
      }
      break;
    }
    case EnvironmentSource::Kind::Meshes: {
      if (spec.source.meshes.empty()) {
        fail(spec, "meshes: at least one mesh file is needed");
      }
      for (const auto& m : spec.source.meshes) {
        if (!(m.scale > 0.0) || !std::isfinite(m.scale)) {
          fail(spec, "meshes: scale of '" + m.path.string() + "' must be > 0");
        }
        auto mesh = sim::loadMesh(m.path, m.scale, m.pose);
        if (!mesh) {
          fail(spec, "meshes: " + mesh.error());
        }
        env->mesh.append(*mesh);
      }
      // A loaded mesh carries no start, success region or ceiling: the scenario must give them.
      if (!spec.start_position) {
        fail(spec, "start: a mesh environment needs start.position");
      }
      if (!spec.success) {
        fail(spec, "success: a mesh environment needs a success region");
      }
      if (!spec.ceiling_height_m) {
        const auto b = env->mesh.bounds();
        env->ceiling_height_m = b.isEmpty() ? 3.0 : static_cast<double>(b.max().z());
      }
      break;
    }
  }
  env->name = spec.name;
  if (env->mesh.empty()) {
    fail(spec, "the environment mesh has no triangles");
  }
  if (spec.start_position) {
    requireFinite(spec, "start.position", *spec.start_position);
    env->start_position = *spec.start_position;
  }
  if (spec.start_yaw_rad) {
    if (!std::isfinite(*spec.start_yaw_rad)) {
      fail(spec, "start.yaw_deg must be finite");
    }
    env->start_yaw_rad = *spec.start_yaw_rad;
  }
  if (spec.success) {
    const auto& r = *spec.success;
    if (!r.min.allFinite() || !r.max.allFinite() || (r.max.array() < r.min.array()).any()) {
      fail(spec, "success: x and y ranges must be finite [min, max] with min <= max");
    }
    env->success = r;
  }
  if (!(spec.success_margin_m >= 0.0) || !std::isfinite(spec.success_margin_m)) {
    fail(spec, "success_margin_m must be >= 0");
  }
  if (spec.success_margin_m > 0.0) {
    const auto b = env->mesh.bounds();
    const Vec2 m = Vec2::Constant(spec.success_margin_m);
    env->success.min = (env->success.min - m).cwiseMax(b.min().head<2>().cast<double>());
    env->success.max = (env->success.max + m).cwiseMin(b.max().head<2>().cast<double>());
  }
  if (spec.ceiling_height_m) {
    if (!(*spec.ceiling_height_m > 0.0) || !std::isfinite(*spec.ceiling_height_m)) {
      fail(spec, "ceiling_height_m must be > 0");
    }
    env->ceiling_height_m = *spec.ceiling_height_m;
  }
  if (!spec.dust) {
    env->dust.clear();
  }
  if (spec.goal_point) {
    requireFinite(spec, "goal.point", *spec.goal_point);
  }
  if (spec.explore) {
    try {
      spec.explore->validate();
    } catch (const ConfigError& e) {
      fail(spec, std::string("goal: ") + e.what());
    }
  }
  if (!(spec.timeout_s > 0.0) || !std::isfinite(spec.timeout_s)) {
    fail(spec, "timeout_s must be > 0");
  }
  if (!(spec.stuck_time_s >= 0.0) || !std::isfinite(spec.stuck_time_s)) {
    fail(spec, "stuck_time_s must be >= 0");
  }
  return env;
}

}  // namespace

std::vector<PreparedRun> prepareRuns(const Suite& suite) {
  suite.sim.validate();
  std::vector<PreparedRun> runs;
  std::set<std::string> names;
  for (const auto& spec : suite.environments) {
    if (!names.insert(spec.name).second) {
      fail(spec, "duplicate environment name");
    }
    std::shared_ptr<const sim::Environment> env;
    std::vector<RunMode> modes = spec.modes;
    if (spec.enabled) {
      env = buildEnvironment(spec, suite.seed);
      if (spec.modes_applicable) {
        modes.clear();
        if (!env->requires_flight) modes.push_back(RunMode::Ground);
        if (!env->requires_rolling) modes.push_back(RunMode::Aerial);
        modes.push_back(RunMode::Hybrid);
      } else if (modes.empty()) {
        modes = env->requires_flight ? std::vector<RunMode>{RunMode::Aerial}
                                     : std::vector<RunMode>{RunMode::Ground, RunMode::Aerial};
      }
    } else if (modes.empty()) {
      modes = {RunMode::Ground};
    }
    for (const RunMode mode : modes) {
      PreparedRun r;
      r.id = spec.name + "/" + std::string(toString(mode));
      r.spec = &spec;
      r.environment = env;
      r.mode = mode;
      r.expected = spec.enabled ? spec.expectedIn(mode) : Status::NotTesting;
      r.seed = deriveSeed(suite.seed, r.id);
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

}  // namespace burrow::scenario
