# Negative test: the steak transported as if it weighed 9 kg. No timing can carry it (gravity
# alone needs more than the left wrist may give): validation and execution refuse the plan.
yori: 1
kind: recipe
name: too_heavy
kitchen: kitchens/yori_cell.yaml
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan, payload: 9 kg}
