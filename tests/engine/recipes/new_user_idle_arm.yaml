# A new user's right-arm pick from the trolley as top-level steps: the waist turn to the trolley
# carries the idle left arm into the pan on the cooktop (docs/limitations.md item 4).
yori: 1
kind: recipe
name: box_pick
kitchen: kitchens/yori_cell.yaml
steps:
  - use: motions/pick.yaml
    with: {arm: right, object: box, at: trolley.box}
  - move: {arm: right, pose: ready}
