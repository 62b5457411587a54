name: bad
environments:
  - name: [unclosed
