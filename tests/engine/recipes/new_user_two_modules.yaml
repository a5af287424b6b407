# A dish as a new user writes it from docs/recipes.md: both arms at once, at two modules.
yori: 1
kind: recipe
name: new_user_two_modules
description: The left arm takes the fries off the shelf while the right arm takes the fry basket.
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: fries, at: shelf.slot_1}
        - move: {arm: left, pose: ready}
      right:
        - tool_change: {arm: right, tool: fry_basket}
        - move: {arm: right, pose: ready}
    name: fries and basket
