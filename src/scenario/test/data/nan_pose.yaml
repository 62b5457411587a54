environments:
  - name: corridor_2
    start: {position: [.nan, 0, 0.6]}
