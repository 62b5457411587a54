# The default suite run by `make run`: every built-in environment (burrow::sim) in every mobility
# mode that applies, with the motion-primitive planner, plus the robustness runs of
# robustness.yaml. Format: docs/scenarios.md. Results of the last run: docs/evaluation.md.
name: default
seed: 1
sim:
  dt_s: 0.01                  # 100 Hz kinematics; the LIDAR runs at 10 Hz (28,800 rays per scan)
defaults:
  timeout_s: 60               # thesis §9.3: one minute of simulated time
  # Stuck when the planner reports stuck for more than 2 s: lets the yaw primitive (the planner's
  # recovery, thesis §6.3.1) turn the vehicle at sharp corners and dead-end arms first.
  stuck_time_s: 2
  # The built-in success regions start 2 m before a closed end, exactly where the 2 m primitive
  # horizon (plus the 0.3 m collision buffer) stops the vehicle; grow them by 1 m.
  success_margin_m: 1.0
  vehicle:
    body: {radius_m: 0.25}    # fits the 0.8 m corridor; the planner keeps 0.3 m from points
  planner:
    local_planner:
      planning_frame: odometry
    planner:
      kind: motion_primitives # MotionPrimitivePlannerParams::defaults()
include: [robustness.yaml]  # appended after the environments below
environments:
  - {name: corridor_0.8}
  - {name: corridor_1.2}
  - {name: corridor_2}
  - {name: corridor_4}
  - {name: corner_30}
  - {name: corner_60}
  - {name: corner_90}
  - {name: corner_120}
  - {name: curve_r2}
  - {name: curve_r4}
  - {name: sinusoid_maze}
  - {name: vertical_sinusoid}   # requires flight: aerial only
  - {name: t_junction}
  - {name: y_junction}
  - {name: multi_path}
  - {name: rough_tunnel}
  - {name: dusty_tunnel}
  # A floor-to-1.5 m barrier across the tunnel: only flying over it reaches the end. Rolling, the
  # planner finds every primitive blocked in front of the barrier and says so.
  - name: barrier_tunnel
    modes: [ground, aerial]
    stuck_time_s: 0           # the recovery yaw only turns it back down the tunnel
    expected: {ground: stuck, aerial: successful}
