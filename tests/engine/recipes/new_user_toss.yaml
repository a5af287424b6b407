# A new user's toss at the values docs/recipes.md gives as examples (3 cm, 2 Hz): too much jerk for
# the shoulder; the dynamic level says up to which frequency the toss keeps within it.
yori: 1
kind: recipe
name: shake_the_basket
kitchen: kitchens/yori_cell.yaml
steps:
  - use: motions/wear_tool.yaml
    with: {arm: left, tool: fry_basket}
  - toss: {arm: left, object: fry_basket, amplitude: 3 cm, frequency: 2 Hz, cycles: 4}
  - tool_change: {arm: left, tool: none}
