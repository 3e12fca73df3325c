groups:
  - scenario: default.yaml
    set: {[a]: 1}
