# `yori-cli plan` test recipe: the right arm cannot reach a frame 1.98 m from the waist axis
# (K001), so the plan marks that step INFEASIBLE (line 9) and still prints the tree.
yori: 1
kind: recipe
name: plan_infeasible
kitchen: kitchens/catch_cell.yaml
steps:
  - move: {arm: left, pose: stow}
  - move: {arm: right, to: cooktop.out_of_reach}
    name: reach too far
