name: cli_bad_key
environments:
  - name: corridor_2
    timeout: 10        # the key is timeout_s
