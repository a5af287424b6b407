yori: 1
kind: recipe
name: unreachable_frame
description: Negative test -- a move to a frame 1.98 m from the waist axis.
kitchen: kitchens/catch_cell.yaml
steps:
  - move: {arm: left, pose: ready}
  - move: {arm: right, to: cooktop.out_of_reach}
    name: reach too far
