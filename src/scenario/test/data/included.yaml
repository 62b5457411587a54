defaults: {stuck_time_s: 1.5}
environments:
  - name: gen_corner
    generator: {type: corner, angle_deg: 60, width_m: 1.5}
    expected: {ground: successful, aerial: timeout}
