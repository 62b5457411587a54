name: with_include
seed: 7
defaults: {timeout_s: 12}
include: [included.yaml]
environments:
  - {name: corridor_2, modes: [ground]}
