# A dish as a new user writes it from docs/recipes.md: one arm, the default kitchen.
yori: 1
kind: recipe
name: new_user_one_arm
description: The steak from the shelf seared in the pan on the cooktop.
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: cooktop, command: hold, setpoint: 200 degC}
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: steak, at: shelf.slot_2}
        - transport: {arm: left, object: steak, to: cooktop.steak_spot}
        - release: {arm: left, object: steak}
        - move: {arm: left, pose: ready}
    name: steak into the pan
  - wait: {duration: 5 s}
  - appliance: {device: cooktop, command: "off"}
