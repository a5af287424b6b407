# Negative test: the steak transported as if it weighed 9 kg. The dynamic level predicts the
# guard's torque check on the left wrist; executed, the guard trips on that joint.
yori: 1
kind: recipe
name: too_heavy
kitchen: kitchens/yori_cell.yaml
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan, payload: 9 kg}
