environments:
  - name: from_file
    meshes: [{file: does_not_exist.obj}]
    start: {position: [0, 0, 0.6]}
    success: {x: [4, 5], y: [-1, 1]}
