yori: 1
kind: recipe
name: knock_on
description: Negative test -- the right arm's first move fails; its later steps follow from it, the left arm's do not.
kitchen: kitchens/catch_cell.yaml
steps:
  - move: {arm: right, to: cooktop.out_of_reach}
    name: reach too far
  - move: {arm: right, pose: ready}
    name: right after the failure
  - move: {arm: left, pose: ready}
    name: left on its own
  - move: {arm: right, pose: home}
    name: right again
