# A dish as a new user writes it from docs/recipes.md: the default kitchen, the right arm alone
# (a `parallel` block with one branch per place it works at), the tray slid into the oven and
# taken out again with no waypoint frames: the planner approaches the oven's tray slot along
# its insertion axis.
yori: 1
kind: recipe
name: new_user_oven
description: The brownie tray from the trolley into the oven and back onto the trolley.
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - parallel:
      right:
        - grasp: {arm: right, object: brownie_tray, at: trolley.tray}
        - move: {arm: right, pose: ready}
    name: pick up the tray
  - parallel:
      right:
        - transport: {arm: right, object: brownie_tray, to: oven.tray_slot}
        - release: {arm: right, object: brownie_tray}
        - move: {arm: right, pose: ready}
    name: tray into the oven
  - appliance: {device: oven, command: close_door}
  - wait: {duration: 5 s}
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - parallel:
      right:
        - grasp: {arm: right, object: brownie_tray, at: oven.tray_slot}
        - move: {arm: right, pose: ready}
    name: tray out of the oven
  - parallel:
      right:
        - transport: {arm: right, object: brownie_tray, to: trolley.tray}
        - release: {arm: right, object: brownie_tray}
        - move: {arm: right, pose: ready}
    name: tray onto the trolley
  - appliance: {device: oven, command: close_door}
