# A dish as a new user writes it from docs/recipes.md: no blocks at all, the left arm puts the
# steak into the pan, the right arm plates it onto plate_1 on the trolley.
yori: 1
kind: recipe
name: new_user_sequential
description: Steak into the pan with the left arm, then the right arm plates it, step by step.
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: cooktop, command: hold, setpoint: 200 degC}
  - use: motions/pick.yaml
    with: {arm: left, object: steak, at: shelf.slot_2}
  - transport: {arm: left, object: steak, to: cooktop.steak_spot}
  - release: {arm: left, object: steak}
  - move: {arm: left, pose: ready}
  - wait: {duration: 5 s}
  - grasp: {arm: right, object: steak}
  - transport: {arm: right, object: steak, to: plate_1}
  - release: {arm: right, object: steak}
  - move: {arm: right, pose: ready}
  - appliance: {device: cooktop, command: "off"}
