# Negative test: the steak transported as if it weighed 9 kg, timed by minimum jerk (a law
# that does not bound torque, so the plan is made). The dynamic level predicts the guard's
# torque check on the left wrist; executed, the guard trips on that joint.
yori: 1
kind: recipe
name: too_heavy_min_jerk
kitchen: kitchens/yori_cell.yaml
timing: min_jerk
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan, payload: 9 kg}
