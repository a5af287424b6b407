# A small one-arm dish timed by the jerk/time optimisation (recipe level) with one step back on minimum jerk.
yori: 1
kind: recipe
name: timing_jerk_time
kitchen: kitchens/yori_cell.yaml
timing: jerk_time
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan}
  - release: {arm: left, object: steak}
  - move: {arm: left, pose: home, timing: min_jerk}
