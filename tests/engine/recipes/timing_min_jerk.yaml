# A small one-arm dish timed by minimum jerk (the same steps as timing_toppra.yaml).
yori: 1
kind: recipe
name: timing_min_jerk
kitchen: kitchens/yori_cell.yaml
timing: min_jerk
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan}
  - release: {arm: left, object: steak}
  - move: {arm: left, pose: home}
