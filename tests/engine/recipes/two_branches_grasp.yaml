# Both arms work in one parallel block: the left arm picks the fries while the right arm moves
# to ready at the same time (the README's example without the fryer's heat-up).
yori: 1
kind: recipe
name: two_branches_grasp
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:  [{use: motions/pick.yaml, with: {arm: left, object: fries, at: shelf.slot_1}}]
      right: [{move: {arm: right, pose: ready}}]
  - move: {arm: left, pose: ready}
