# A dish as a new user writes it from docs/recipes.md: both arms across the waist's range, the
# right arm plating onto the trolley.
yori: 1
kind: recipe
name: new_user_plating
description: The left arm puts the steak into the pan; the right arm plates it on the trolley.
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: steak, at: shelf.slot_2}
        - transport: {arm: left, object: steak, to: cooktop.steak_spot}
        - release: {arm: left, object: steak}
        - move: {arm: left, pose: ready}
    name: steak into the pan
  - parallel:
      right:
        - grasp: {arm: right, object: steak}
        - move: {arm: right, pose: ready}
    name: steak out of the pan
  - parallel:
      right:
        - transport: {arm: right, object: steak, to: plate_1}
        - release: {arm: right, object: steak}
        - move: {arm: right, pose: ready}
    name: steak onto the plate
