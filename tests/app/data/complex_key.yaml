? [a, b]
: 1
map:
  resolution_m: 0.2
