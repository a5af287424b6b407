# expect: L006 8:5
yori: 1
kind: recipe
name: broken
base: &b {arm: left}
steps:
  - move:
    <<: *b
    pose: home
