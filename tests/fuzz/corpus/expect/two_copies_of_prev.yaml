expect:
  - two_copies: taa@prev
