# Exploration of seeded tunnel networks (issue 19; docs/evaluation.md "Exploration (issue 19)").
# 20 members of the tunnel-network family (sim::tunnelNetworkFamilyParams(seed): 100-500 m of
# tunnel with bends, T/X junctions, dead ends, shafts, ramps, rubble, low ceilings), each explored
# by three strategies (frontier_score: burrow::exploration's scoring; nearest_frontier: Yamauchi's
# closest frontier; wall_following: the local planner's wall following) in ground, aerial and
# hybrid mode, from the start chamber (the base) with a 100 kJ battery and a 420 s mission time
# limit (timeout 600 s). A run is successful when it comes back to the base. What was run and the
# commands (per network: --filter netNN, or netNN_frontier_score; the table tool):
# docs/evaluation.md "Exploration (issue 19)". All 180 runs at 600 s exceed the 24 h of simulated
# time one invocation may take: run it per network (--filter netNN).
name: explore
seed: 1
sim:
  dt_s: 0.01
defaults:
  modes: [ground, aerial, hybrid]
  timeout_s: 600
  stuck_time_s: 30
  vehicle:
    body: {radius_m: 0.25}
  planner:
    local_planner:
      planning_frame: odometry
      cloud: {max_range_m: 6.0}
      tracking: {enabled: true}
    planner:
      kind: motion_primitives
      motion_primitives:
        goal_primitive: true
environments:
  - {name: net01_frontier_score, generator: {type: tunnel_network_family, seed: 1}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net01_nearest_frontier, generator: {type: tunnel_network_family, seed: 1}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net01_wall_following, generator: {type: tunnel_network_family, seed: 1}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net02_frontier_score, generator: {type: tunnel_network_family, seed: 2}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net02_nearest_frontier, generator: {type: tunnel_network_family, seed: 2}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net02_wall_following, generator: {type: tunnel_network_family, seed: 2}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net03_frontier_score, generator: {type: tunnel_network_family, seed: 3}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net03_nearest_frontier, generator: {type: tunnel_network_family, seed: 3}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net03_wall_following, generator: {type: tunnel_network_family, seed: 3}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net04_frontier_score, generator: {type: tunnel_network_family, seed: 4}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net04_nearest_frontier, generator: {type: tunnel_network_family, seed: 4}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net04_wall_following, generator: {type: tunnel_network_family, seed: 4}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net05_frontier_score, generator: {type: tunnel_network_family, seed: 5}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net05_nearest_frontier, generator: {type: tunnel_network_family, seed: 5}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net05_wall_following, generator: {type: tunnel_network_family, seed: 5}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net06_frontier_score, generator: {type: tunnel_network_family, seed: 6}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net06_nearest_frontier, generator: {type: tunnel_network_family, seed: 6}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net06_wall_following, generator: {type: tunnel_network_family, seed: 6}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net07_frontier_score, generator: {type: tunnel_network_family, seed: 7}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net07_nearest_frontier, generator: {type: tunnel_network_family, seed: 7}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net07_wall_following, generator: {type: tunnel_network_family, seed: 7}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net08_frontier_score, generator: {type: tunnel_network_family, seed: 8}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net08_nearest_frontier, generator: {type: tunnel_network_family, seed: 8}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net08_wall_following, generator: {type: tunnel_network_family, seed: 8}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net09_frontier_score, generator: {type: tunnel_network_family, seed: 9}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net09_nearest_frontier, generator: {type: tunnel_network_family, seed: 9}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net09_wall_following, generator: {type: tunnel_network_family, seed: 9}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net10_frontier_score, generator: {type: tunnel_network_family, seed: 10}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net10_nearest_frontier, generator: {type: tunnel_network_family, seed: 10}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net10_wall_following, generator: {type: tunnel_network_family, seed: 10}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net11_frontier_score, generator: {type: tunnel_network_family, seed: 11}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net11_nearest_frontier, generator: {type: tunnel_network_family, seed: 11}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net11_wall_following, generator: {type: tunnel_network_family, seed: 11}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net12_frontier_score, generator: {type: tunnel_network_family, seed: 12}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net12_nearest_frontier, generator: {type: tunnel_network_family, seed: 12}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net12_wall_following, generator: {type: tunnel_network_family, seed: 12}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net13_frontier_score, generator: {type: tunnel_network_family, seed: 13}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net13_nearest_frontier, generator: {type: tunnel_network_family, seed: 13}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net13_wall_following, generator: {type: tunnel_network_family, seed: 13}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net14_frontier_score, generator: {type: tunnel_network_family, seed: 14}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net14_nearest_frontier, generator: {type: tunnel_network_family, seed: 14}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net14_wall_following, generator: {type: tunnel_network_family, seed: 14}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net15_frontier_score, generator: {type: tunnel_network_family, seed: 15}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net15_nearest_frontier, generator: {type: tunnel_network_family, seed: 15}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net15_wall_following, generator: {type: tunnel_network_family, seed: 15}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net16_frontier_score, generator: {type: tunnel_network_family, seed: 16}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net16_nearest_frontier, generator: {type: tunnel_network_family, seed: 16}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net16_wall_following, generator: {type: tunnel_network_family, seed: 16}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net17_frontier_score, generator: {type: tunnel_network_family, seed: 17}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net17_nearest_frontier, generator: {type: tunnel_network_family, seed: 17}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net17_wall_following, generator: {type: tunnel_network_family, seed: 17}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net18_frontier_score, generator: {type: tunnel_network_family, seed: 18}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net18_nearest_frontier, generator: {type: tunnel_network_family, seed: 18}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net18_wall_following, generator: {type: tunnel_network_family, seed: 18}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net19_frontier_score, generator: {type: tunnel_network_family, seed: 19}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net19_nearest_frontier, generator: {type: tunnel_network_family, seed: 19}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net19_wall_following, generator: {type: tunnel_network_family, seed: 19}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net20_frontier_score, generator: {type: tunnel_network_family, seed: 20}, goal: {explore: {strategy: frontier_score, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net20_nearest_frontier, generator: {type: tunnel_network_family, seed: 20}, goal: {explore: {strategy: nearest_frontier, battery: {capacity_j: 100000}, time_limit_s: 420}}}
  - {name: net20_wall_following, generator: {type: tunnel_network_family, seed: 20}, goal: {explore: {strategy: wall_following, battery: {capacity_j: 100000}, time_limit_s: 420}}}
