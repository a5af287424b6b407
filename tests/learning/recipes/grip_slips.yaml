# The friction grip in the kitchen (tests/learning/test_kitchen_grip.py): the steak (SMDRA
# rubber) grasped as if its mu were 1.4 (3x the true 0.467: a third of the squeeze it needs):
# it slips out of the grip on the way to the pan.
yori: 1
kind: recipe
name: grip_slips
kitchen: kitchens/yori_cell.yaml
steps:
  - grasp: {arm: left, object: steak, friction: 1.4}
  - transport: {arm: left, object: steak, to: induction_pan}
  - release: {arm: left, object: steak}
