# Hybrid and rough-terrain environments (issues 4 and 5), each run rolling only, flying only and
# hybrid (local map -> hybrid A* with the terrain layer -> hybrid client -> mobility services ->
# local planner). Included by default.yaml, which supplies the defaults. Expectations are the
# targets: a run that does not meet one shows as unmet in the table (docs/evaluation.md).
name: hybrid
environments:
  # The thesis's hybrid test (barrier_tunnel) is in default.yaml with its three modes.
  - name: rubble_field          # blocks 0.35-0.7 m high across the tunnel: fly over them
    modes: [ground, aerial, hybrid]
    expected: {ground: timeout}
  - name: low_ceiling           # 0.6 m of headroom over 5 m: roll under it
    modes: [ground, aerial, hybrid]
    expected: {aerial: timeout}
  - name: step_up_down          # a 0.4 m step up and down again: too high for the wheels
    modes: [ground, aerial, hybrid]
    expected: {ground: timeout}
  - name: vertical_shaft        # lower tunnel -> 2.5 m shaft -> upper gallery: only flight
    modes: [ground, aerial, hybrid]
    expected: {ground: timeout}
  - name: rock_field            # rocks 0.15-0.3 m: untraversable terrain, flown over
    modes: [ground, aerial, hybrid]
    expected: {ground: timeout}
  - name: steep_ramp            # 35 deg up 1 m: too steep to roll
    modes: [ground, aerial, hybrid]
    expected: {ground: timeout}
  - name: gentle_ramp           # 9 deg: rolled
    modes: [ground, aerial, hybrid]
  - name: gravel_bumps          # 2-4 cm bumps: difficult but rollable
    modes: [ground, aerial, hybrid]
