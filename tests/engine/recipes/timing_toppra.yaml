# A small one-arm dish timed by TOPP-RA (recipe level) with one step back on minimum jerk.
yori: 1
kind: recipe
name: timing_toppra
kitchen: kitchens/yori_cell.yaml
timing: toppra
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan}
  - release: {arm: left, object: steak}
  - move: {arm: left, pose: home, timing: min_jerk}
