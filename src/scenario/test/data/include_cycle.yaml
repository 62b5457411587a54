include: include_cycle_b.yaml
environments:
  - name: corridor_2
