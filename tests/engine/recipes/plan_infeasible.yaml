# `yori-cli plan` test recipe: the right arm cannot reach the fries on the shelf (K001), so the
# plan marks that step INFEASIBLE (line 9) and still prints the tree.
yori: 1
kind: recipe
name: plan_infeasible
kitchen: kitchens/yori_cell.yaml
steps:
  - move: {arm: left, pose: stow}
  - grasp: {arm: right, object: fries}
    name: grab fries
