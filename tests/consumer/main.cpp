// Builds against the installed burrow package and runs one planning cycle.
#include <burrow/planning/local_planner.hpp>
#include <burrow/planning/motion_primitive_planner.hpp>

#include <iostream>
#include <memory>

int main() {
  burrow::LocalPlanner planner(burrow::LocalPlannerParams{}, std::make_unique<burrow::MotionPrimitivePlanner>());
  burrow::State s;
  s.stamp = 1.0;
  planner.onState(s);
  burrow::PointCloud empty;
  empty.stamp = 1.0;
  const auto& r = planner.onCloud(empty);
  std::cout << "status " << burrow::toString(r.status) << "\n";
  return r.status == burrow::PlannerStatus::Running ? 0 : 1;
}
