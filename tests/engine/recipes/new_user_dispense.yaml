# A new user's dish that ends with the arm still holding what it carried (the fries, salted
# under the dispenser): the physics level judges the dish, not the settling after it.
yori: 1
kind: recipe
name: season_the_fries
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: fries, at: shelf.slot_1}
        - move: {arm: left, pose: ready}
  - parallel:
      left:
        - dispense: {spice: salt, amount: 2 g, arm: left, container: fries}
        - move: {arm: left, pose: ready}
