name: x
[a, b]: 1
