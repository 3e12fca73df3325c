groups:
  - scenario: .
    name: dir
