yori: 1
kind: recipe
name: pour_basket_into_pan
description: "A cup of penne tipped into the pasta basket, the basket poured into the pan (tests: the pour empties the basket into the pan in MuJoCo)."
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: penne, at: shelf.slot_4}
        - move: {arm: left, pose: ready}
    name: fetch the penne
  - parallel:
      left:
        - transport: {arm: left, object: penne, to: pasta_cooker.drop}
        - pour: {arm: left, object: penne, into: pasta_basket, angle: 140 deg}
        - release: {arm: left, object: penne}
        - move: {arm: left, pose: ready}
    name: penne into the pasta basket
  - parallel:
      waist: 0 deg
      left:
        - move: {arm: left, pose: stow}
          name: left arm out of the way (at ready it stands where the basket pours)
    name: left arm stowed
  - parallel:
      right:
        - move: {arm: right, to: pasta_cooker.drop}
        - tool_change: {arm: right, tool: pasta_basket}
        - pour: {arm: right, object: pasta_basket, into: induction_pan, angle: 130 deg}
        - use: motions/park_tool.yaml
          with: {arm: right, tool: pasta_basket, at: pasta_cooker.basket_mount}
    name: pasta into the sauce
