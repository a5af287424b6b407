# The friction grip in the kitchen (tests/learning/test_kitchen_grip.py): the steak (SMDRA
# rubber) grasped with the estimated mu, carried to the pan and let go there.
yori: 1
kind: recipe
name: grip_holds
kitchen: kitchens/yori_cell.yaml
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan}
  - release: {arm: left, object: steak}
