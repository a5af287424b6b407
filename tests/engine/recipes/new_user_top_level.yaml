# A dish as a new user writes it from docs/recipes.md: top-level steps only, the default kitchen.
yori: 1
kind: recipe
name: new_user_top_level
description: The left arm takes the fry basket, the right arm picks up a plate; both back to ready.
kitchen: kitchens/yori_cell.yaml
steps:
  - tool_change: {arm: left, tool: fry_basket}
  - move: {arm: left, pose: ready}
  - grasp: {arm: right, object: plate_1}
  - move: {arm: right, pose: ready}
